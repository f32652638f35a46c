// The supervisor as data. Every fault the loops detect themselves (the carriage cycle
// reports the few it sees, firmware/faults.hpp gives each fault's reaction and latency
// budget): the 5 ms checks are a table, kFastChecks, of small objects, each a named
// condition, a named debounce policy (Hold, derived_config.hpp) and the fault it
// raises; FastSupervisor derives the conditions from the tick's sample and runs the
// table. The 40 ms checks of identification, tuning, the operator link and the loops'
// deadlines are slow_causes() and LoadDeadlines. docs/firmware.md prints the table.
//
// Defined in this header, so the 5 ms tick inlines its checks: calls into a separate unit
// cost that tick's budget more than the checks themselves (docs/performance.md). One
// file, so that coverage and the mutation check (docs/reliability.md) can hold it to
// 100 %.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/numeric.hpp"
#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/derived_config.hpp"
#include "firmware/fast_inputs.hpp"
#include "firmware/faults.hpp"
#include "firmware/interlock.hpp"
#include "firmware/motor_protection.hpp"
#include "firmware/records.hpp"
#include "firmware/timing.hpp"

namespace firmware {
namespace supervision {

inline constexpr float kTickS = kSpeedPeriod.as_seconds();
inline constexpr hal::Counts kRailHigh = 4095;
// The most the tachometer can move in one 5 ms tick: braking, ripple and noise together
// move it at most 23 rpm over the bench's random population (docs/reliability.md), and
// the drive's full current cannot do much more to a carriage of a tonne and a half.
inline constexpr float kMaxTachStepRpm = 60.0F;
// The charge (A s of armature current above a quarter of tach_lost_current_a) the drive
// may push while the tachometer does not move by one count: a live one moves by 1 rpm per
// 0.025 A s of net push (2 rpm a tick at 10 A), so 1.5 A s is some 60 rpm.
inline constexpr float kFrozenChargeAs = 1.5F;
// Running against the engaged direction by more than this is no ripple or noise.
inline constexpr float kBackwardsRpm = 20.0F;
// A running saw draws at least this share of its no-load current.
inline constexpr float kLowCurrentShare = 0.5F;

constexpr bool at_rail(hal::Counts counts) {
  return counts == 0 || counts >= kRailHigh;
}

// The states in which the carriage is under way or held in a cut.
constexpr bool is_active(CycleState s) {
  return s == CycleState::approach || s == CycleState::entry || s == CycleState::cut ||
         s == CycleState::tail_stop || s == CycleState::return_to_entry ||
         s == CycleState::return_to_loading || s == CycleState::hold;
}

}  // namespace supervision

// The conditions of the 5 ms checks on one tick's sample, each as it is now, before
// its debounce.
struct CheckSignals {
  bool emergency_stop = false;
  bool drive_not_ready = false;
  bool travel_limit = false;
  bool jam = false;               // the saw current over the jam trip's level
  bool saw_rail = false;          // the saw current's converter at 0 or full scale
  bool saw_low = false;           // under half the no-load current
  bool saw_frozen = false;        // not one count of change in the cut
  bool converter_failed = false;  // a conversion of the tick did not answer
  bool armature_rail = false;     // the DC current's converter at a rail
  bool tach_rail = false;         // the tachometer's converter at a rail
  bool tach_frozen = false;       // kFrozenChargeAs pushed without one count of change
  bool tach_lost = false;         // a large current and no speed
  bool tach_still = false;        // not one count of change through the entry
  bool tach_backwards = false;    // running against the engaged direction
  bool tach_leaping = false;      // a third sample in a row no carriage could give
  bool tick_late = false;         // this tick more than 1.5 periods after the last
  bool load_loop_silent = false;  // no 40 ms answer for two windows
};

struct FastCheck {
  const char* name;
  bool CheckSignals::*condition;
  Hold hold;
  Fault fault;
  // The condition is the fault's cause: an operator reset finds it still there while
  // it holds. The others' causes are taken as gone once latched; a reset tests again.
  bool cause_persists;

  // What the firmware does when the check fires: its fault's reaction (faults.hpp).
  constexpr Reaction reaction() const { return info(fault).reaction; }
};

inline constexpr FastCheck kFastChecks[] = {
    {"emergency_stop", &CheckSignals::emergency_stop, Hold::first_sample, Fault::emergency_stop,
     true},
    {"drive_not_ready", &CheckSignals::drive_not_ready, Hold::two_samples, Fault::drive_not_ready,
     true},
    {"travel_limit", &CheckSignals::travel_limit, Hold::first_sample, Fault::travel_limit, true},
    {"saw_jam", &CheckSignals::jam, Hold::two_samples, Fault::saw_jam, true},
    {"saw_current_rail", &CheckSignals::saw_rail, Hold::three_samples, Fault::saw_current_sensor,
     true},
    {"saw_current_low", &CheckSignals::saw_low, Hold::low_current_time, Fault::saw_current_sensor,
     false},
    {"saw_current_stuck", &CheckSignals::saw_frozen, Hold::stuck_time, Fault::saw_current_sensor,
     false},
    {"converter_failed", &CheckSignals::converter_failed, Hold::first_sample,
     Fault::saw_current_sensor, true},
    {"armature_current_rail", &CheckSignals::armature_rail, Hold::three_samples,
     Fault::armature_current_sensor, true},
    {"tachometer_rail", &CheckSignals::tach_rail, Hold::three_samples, Fault::tachometer, true},
    {"tachometer_frozen", &CheckSignals::tach_frozen, Hold::first_sample, Fault::tachometer, false},
    {"tachometer_lost", &CheckSignals::tach_lost, Hold::lost_time, Fault::tachometer, false},
    {"tachometer_still", &CheckSignals::tach_still, Hold::ripple_time, Fault::tachometer, false},
    {"tachometer_backwards", &CheckSignals::tach_backwards, Hold::backwards_time, Fault::tachometer,
     false},
    {"tachometer_leaping", &CheckSignals::tach_leaping, Hold::first_sample, Fault::tachometer,
     false},
    {"tick_late", &CheckSignals::tick_late, Hold::first_sample, Fault::loop_overrun, false},
    {"load_loop_silent", &CheckSignals::load_loop_silent, Hold::first_sample, Fault::loop_overrun,
     false},
};
inline constexpr std::size_t kFastCheckCount = sizeof(kFastChecks) / sizeof(kFastChecks[0]);

constexpr std::uint32_t fast_check_faults() {
  std::uint32_t mask = 0;
  for (const FastCheck& c : kFastChecks) {
    mask |= bit(c.fault);
  }
  return mask;
}
// The causes the 5 ms checks judge every tick.
inline constexpr std::uint32_t kFastCheckFaults = fast_check_faults();
// The faults whose cause is taken as gone once latched and reported: the cycle's own,
// and those of start-up.
inline constexpr std::uint32_t kReportedOnceFaults =
    bit(Fault::log_face_missing) | bit(Fault::tail_sensor_disagree) |
    bit(Fault::parameters_defaulted) | bit(Fault::parameter_copy_damaged);
// The causes the 40 ms loop judges and hands over in its answer.
inline constexpr std::uint32_t kSlowCauseFaults =
    bit(Fault::estimator_unhealthy) | bit(Fault::link_timeout) | kProtectionFaults;

// What the checks see of the 5 ms loop besides the sample, as it was before this tick's
// cycle step.
struct CheckContext {
  CycleState state = CycleState::idle;
  Direction engaged = Direction::none;  // the direction interlock's
  float reference_rpm = 0.0F;           // the speed ramp
  std::uint32_t store_writes = 0;       // the background's parameter saves (odd: saving)
  std::uint32_t load_sequence = 0;      // the 40 ms loop's answers so far
};

// The 5 ms context's supervision: the faults, latched with their causes, and the state
// of every check.
class FastSupervisor {
 public:
  // A tachometer sample no carriage could give: at a rail, or a leap from the last good
  // sample of more than kMaxTachStepRpm in one tick. The speed PI and the odometry get
  // the last good sample instead, so a spike or a dropout cannot kick the drive (the
  // incremental PI, clamped on the way out, would keep half of the kick); a third leap
  // in a row is a tachometer fault, and the new level the reading from then on.
  void screen_tachometer(FastInputs& in) {
    const bool rail = supervision::at_rail(in.tach_counts);
    const bool leap =
        control::abs(in.speed_rpm - last_good_speed_rpm_) > supervision::kMaxTachStepRpm;
    leaping_ = false;
    if (rail || (leap && tach_leaps_ < 2U)) {
      tach_leaps_ += leap ? 1U : 0U;
      in.speed_rpm = last_good_speed_rpm_;
      return;
    }
    leaping_ = leap;
    tach_leaps_ = 0;
    last_good_speed_rpm_ = in.speed_rpm;
  }

  // Every check of the table on this tick's sample: latches what fired, and records for
  // an operator reset which causes remain.
  void check(const FastInputs& in, const CheckContext& ctx, const Config& c,
             const FastLimits& limits) {
    CheckSignals s;
    sense_inputs(in, limits, s);
    sense_saw_current(in, ctx, c, s);
    sense_tachometer(in, ctx, c, limits, s);
    sense_deadlines(in, ctx, s);
    last_saw_counts_ = in.saw_counts;
    last_tach_counts_ = in.tach_counts;
    std::uint32_t raised = 0;
    std::uint32_t present = 0;
    // Unrolled, the table folds into straight code: each check's condition, policy and
    // fault are constants where it is evaluated. As a loop it would cost the tick more
    // than its budget allows (docs/performance.md).
#pragma GCC unroll 32
    for (std::size_t i = 0; i < kFastCheckCount; ++i) {
      const FastCheck& row = kFastChecks[i];
      const bool now = s.*row.condition;
      raised |= debounce_[i].update(now, limits.ticks(row.hold)) ? bit(row.fault) : 0U;
      present |= (row.cause_persists && now) ? bit(row.fault) : 0U;
    }
    faults_.raise_all(raised);
    faults_.set_causes(kFastCheckFaults | kReportedOnceFaults, present);
  }

  // The 40 ms loop's answer: its causes latched and its judgement of them recorded; an
  // overrun it reports counted once per answer.
  void take_slow_causes(const LoadOutput& load) {
    faults_.raise_all(load.slow_causes & kAllFaults);
    if ((load.slow_causes & bit(Fault::loop_overrun)) != 0U &&
        load.window != counted_overrun_window_) {
      counted_overrun_window_ = load.window;
      ++overruns_;
    }
    faults_.set_causes(kSlowCauseFaults, load.slow_causes);
  }

  FaultSet& faults() {
    return faults_;
  }
  const FaultSet& faults() const {
    return faults_;
  }
  // Missed deadlines of either loop since start.
  std::uint32_t overruns() const {
    return overruns_;
  }

 private:
  void sense_inputs(const FastInputs& in, const FastLimits& limits, CheckSignals& s) const {
    s.emergency_stop = in.emergency_stop;
    s.drive_not_ready = !in.drive_ready;
    s.travel_limit = in.forward_limit || in.reverse_limit;
    // A reading at the converter's rail is the sensor's fault (the backup takes over): a
    // real jam's current rises through the band between the jam level and full scale,
    // behind the transducer's lag, for more than the two samples the jam needs.
    s.jam = in.saw_current_a > limits.jam_a && !supervision::at_rail(in.saw_counts);
    s.converter_failed = !in.adc_ok;
  }

  // The saw current at a rail (open or shorted), below what a running saw draws, or
  // frozen to the count through the cut: a live load current's noise and the wood move
  // it many counts a tick, so a frozen one is a stuck sensor even at the setpoint, where
  // the feed would never tell.
  void sense_saw_current(const FastInputs& in, const CheckContext& ctx, const Config& c,
                         CheckSignals& s) const {
    s.saw_rail = supervision::at_rail(in.saw_counts);
    s.saw_low = in.saw_current_a < supervision::kLowCurrentShare * c.no_load_current_a;
    s.saw_frozen = in.saw_counts == last_saw_counts_ && ctx.state == CycleState::cut;
    // The DC current at a rail: the lost-tachometer checks and the take-over from the
    // backup rely on it (an open one reads 0 A, mid-scale, and cannot be told).
    s.armature_rail = supervision::at_rail(in.armature_counts);
  }

  // The tachometer: at a rail; frozen while the drive pushes; no speed under a large
  // current; frozen through the entry; running against the engaged direction; or (the
  // screen) leaping. docs/reliability.md tells how each was found and sized.
  void sense_tachometer(const FastInputs& in, const CheckContext& ctx, const Config& c,
                        const FastLimits& limits, CheckSignals& s) {
    s.tach_rail = supervision::at_rail(in.tach_counts);
    s.tach_leaping = leaping_;
    const bool computer = ctx.state != CycleState::backup;
    // Both current rules judge the tachometer by the DC current: not while that is at a
    // rail. Frozen counts the charge the drive pushes while the reading does not move by
    // one count: the armature current above a quarter of tach_lost_current_a. A live
    // tachometer moves under that push, so only a lost one or a stalled carriage stays;
    // the drive's full 80 A finds a frozen one in 20 ms.
    const bool armature_ok = !s.armature_rail;
    if (in.tach_counts != last_tach_counts_ || !computer || !armature_ok) {
      frozen_charge_as_ = 0.0F;
    } else {
      const float pushing_a = 0.25F * c.tach_lost_current_a;
      frozen_charge_as_ +=
          control::max(0.0F, control::abs(in.armature_current_a) - pushing_a) * supervision::kTickS;
    }
    s.tach_frozen = frozen_charge_as_ > supervision::kFrozenChargeAs;
    s.tach_lost = armature_ok && control::abs(in.armature_current_a) > c.tach_lost_current_a &&
                  control::abs(in.speed_rpm) < c.standstill_rpm && computer;
    // Frozen to the count through the entry, whose feed limit a carriage running blind
    // would break before the charge rule notices (its current stays small). There the
    // feed is constant and low, so the commutator ripple is well under the 100 Hz the
    // 5 ms sampling sees, and a live reading moves within 1.5 ripple cycles. At cut
    // speeds the ripple aliases to near DC, and the rule would trip a live tachometer.
    s.tach_still = in.tach_counts == last_tach_counts_ && ctx.engaged != Direction::none &&
                   ctx.state == CycleState::entry &&
                   ctx.reference_rpm > kStillShareOfEntry * limits.entry_rpm;
    s.tach_backwards =
        (ctx.engaged == Direction::forward && in.speed_rpm < -supervision::kBackwardsRpm) ||
        (ctx.engaged == Direction::reverse && in.speed_rpm > supervision::kBackwardsRpm);
  }

  // This loop's own period, and the 40 ms loop answering in time. A tick late because a
  // parameter save stalled the CPU is excused (store_writes).
  void sense_deadlines(const FastInputs& in, const CheckContext& ctx, CheckSignals& s) {
    const bool store_stall =
        ctx.store_writes != last_store_writes_ || (ctx.store_writes & 1U) != 0U;
    last_store_writes_ = ctx.store_writes;
    s.tick_late = !store_stall && last_tick_us_ >= 0 &&
                  in.now_us - last_tick_us_ > kSpeedPeriod.count_us() * 3 / 2;
    overruns_ += s.tick_late ? 1U : 0U;
    last_tick_us_ = in.now_us;
    load_stale_ticks_ = ctx.load_sequence == last_load_sequence_ ? load_stale_ticks_ + 1U : 0U;
    last_load_sequence_ = ctx.load_sequence;
    s.load_loop_silent = load_stale_ticks_ > 2U * kTicksPerWindow;
    overruns_ += load_stale_ticks_ == 2U * kTicksPerWindow + 1U ? 1U : 0U;  // once per stall
  }

  FaultSet faults_{};
  Debounce debounce_[kFastCheckCount] = {};
  float last_good_speed_rpm_ = 0.0F;  // the last tachometer sample a carriage could give
  std::uint32_t tach_leaps_ = 0;      // consecutive samples that were not
  bool leaping_ = false;              // this tick's sample was the third
  float frozen_charge_as_ = 0.0F;     // A s pushed while the tachometer reads the same count
  hal::Counts last_saw_counts_ = 0;
  hal::Counts last_tach_counts_ = 0;
  std::int64_t last_tick_us_ = -1;
  std::uint32_t last_store_writes_ = 0;
  std::uint32_t last_load_sequence_ = 0;
  std::uint32_t load_stale_ticks_ = 0;
  std::uint32_t overruns_ = 0;
  std::uint32_t counted_overrun_window_ = 0;
};

// What the 40 ms checks judge, as numbers.
struct SlowCheckInputs {
  CycleState state = CycleState::idle;
  std::uint32_t consecutive_rejected = 0;  // the estimator's, in a row
  bool estimate_invalid = false;           // the last K_j estimate was not a positive number
  bool tuner_configured = true;            // the self-tuner in use
  bool remote_control = false;
  std::uint32_t link_silent_ms = 0;  // since the operator link last brought a line
};

// The causes the 40 ms loop sees present now: identification, tuning, the link.
inline std::uint32_t slow_causes(const SlowCheckInputs& in, const Config& c) {
  std::uint32_t causes = 0;
  const bool identifying = in_wood(in.state);
  if (identifying && in.consecutive_rejected >= c.estimator_reject_limit) {
    causes |= bit(Fault::estimator_unhealthy);
  }
  if (identifying && in.estimate_invalid) {
    causes |= bit(Fault::estimator_unhealthy);
  }
  // A guard: the tuner in use is always a configured one (start-up falls back on the
  // defaults, which build; a rebuild swaps in only a spare that built), so in the
  // firmware this is never true. It states the rule all the same.
  if (in.state == CycleState::cut && !in.tuner_configured) {
    causes |= bit(Fault::estimator_unhealthy);
  }
  if (in.remote_control && supervision::is_active(in.state) &&
      static_cast<float>(in.link_silent_ms) > c.link_timeout_s * 1000.0F) {
    causes |= bit(Fault::link_timeout);
  }
  return causes;
}

// The 40 ms loop's deadlines: exactly one new window per tick, and the tick within half
// its period. A parameter save that stalled the CPU puts the two loops out of phase; two
// windows later they are back in it, and until then a repeat or a gap is excused. The
// watchdog is fed only when both loops ran in their windows.
class LoadDeadlines {
 public:
  // The causes this window shows: it could not be read whole, the last tick overran, or
  // it is not the next one.
  std::uint32_t check(const TickWindow& w, bool read_whole, std::uint32_t store_writes) {
    std::uint32_t causes = read_whole ? 0U : bit(Fault::loop_overrun);
    if (overran_) {
      causes |= bit(Fault::loop_overrun);
      overran_ = false;
    }
    if (store_writes != last_store_writes_ || (store_writes & 1U) != 0U) {
      stall_excused_windows_ = 2;
    }
    last_store_writes_ = store_writes;
    const bool stall_excused = stall_excused_windows_ > 0U;
    stall_excused_windows_ -= stall_excused ? 1U : 0U;
    const bool next = w.number == last_window_number_ + 1U;
    if (!stall_excused && window_seen_ && !next) {
      causes |= bit(Fault::loop_overrun);
    }
    const std::uint32_t ticks_between = w.ticks - last_window_ticks_;
    both_loops_ran_ = window_seen_ && next && ticks_between + 1U >= kTicksPerWindow &&
                      ticks_between <= kTicksPerWindow + 1U;
    window_seen_ = true;
    last_window_number_ = w.number;
    last_window_ticks_ = w.ticks;
    return causes;
  }
  // At the end of the tick: whether it may feed the watchdog.
  bool finish(std::int64_t spent_us) {
    overran_ = spent_us >= kLoadPeriod.count_us() / 2;
    return both_loops_ran_ && !overran_;
  }

 private:
  std::uint32_t last_window_number_ = 0;
  std::uint32_t last_window_ticks_ = 0;
  bool window_seen_ = false;
  bool both_loops_ran_ = false;
  std::uint32_t last_store_writes_ = 0;
  std::uint32_t stall_excused_windows_ = 0;
  bool overran_ = false;
};

}  // namespace firmware

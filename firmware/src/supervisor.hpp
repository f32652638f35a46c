// The supervisor: every fault the loops detect, apart from the few the carriage cycle
// itself reports (firmware/faults.hpp gives the reactions and latency budgets). The
// 5 ms part watches the inputs and the deadlines each tick; the 40 ms part watches
// identification, tuning and the operator link once per window. Kept in one file so
// that coverage and the mutation check (docs/reliability.md) can hold it to 100 %.
//
// Definitions in a private header, included by the tick that calls each, so the 5 ms
// tick can inline its checks: as a separate unit the call cost that tick 48
// instructions on average and put its worst case (1 512) over the 1 500 budget
// (docs/performance.md).
#pragma once

#include "control/numeric.hpp"
#include "fast_inputs.hpp"
#include "firmware/firmware.hpp"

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

inline bool is_active(CycleState s) {
  return s == CycleState::approach || s == CycleState::entry || s == CycleState::cut ||
         s == CycleState::tail_stop || s == CycleState::return_to_entry ||
         s == CycleState::return_to_loading || s == CycleState::hold;
}

}  // namespace supervision

// A tachometer sample no carriage could give: at a rail, or a leap from the last good
// sample of more than kMaxTachStepRpm in one tick. The speed PI and the odometry get the
// last good sample instead, so a spike or a dropout cannot kick the drive (the
// incremental PI, clamped on the way out, would keep half of the kick); three leaps in a
// row are a tachometer fault, and the new level is taken as the reading from then on.
inline void Firmware::screen_tachometer(FastInputs& in) {
  const bool rail = in.tach_counts == 0 || in.tach_counts >= supervision::kRailHigh;
  const bool leap =
      control::abs(in.speed_rpm - last_good_speed_rpm_) > supervision::kMaxTachStepRpm;
  if (rail || (leap && tach_leaps_ < 2U)) {
    tach_leaps_ += leap ? 1U : 0U;
    in.speed_rpm = last_good_speed_rpm_;
    return;
  }
  if (leap) {
    faults_.raise(Fault::tachometer);
  }
  tach_leaps_ = 0;
  last_good_speed_rpm_ = in.speed_rpm;
}

inline void Firmware::fast_checks(const FastInputs& in) {
  const Config& c = fast_config_;
  const bool computer = cycle_.state() != CycleState::backup;
  if (in.emergency_stop) {
    faults_.raise(Fault::emergency_stop);
  }
  if (drive_not_ready_.update(!in.drive_ready, 2)) {
    faults_.raise(Fault::drive_not_ready);
  }
  if (in.forward_limit || in.reverse_limit) {
    faults_.raise(Fault::travel_limit);
  }
  const float load_a = in.saw_current_a - c.no_load_current_a;
  if (overcurrent_.update(load_a > c.current_setpoint_a + c.overcurrent_margin_a,
                          fast_limits_.overcurrent_ticks)) {
    faults_.raise(Fault::overcurrent);
  }
  // Saw current: at a rail (open or shorted), below what a running saw draws, or frozen
  // to the count through the cut for sensor_stuck_time_s: a live load current's noise
  // and the wood move it many counts a tick (the fault matrix's stuck case sits at the
  // setpoint, where the feed would never tell).
  const bool saw_rail = in.saw_counts == 0 || in.saw_counts >= supervision::kRailHigh;
  const bool saw_low = in.saw_current_a < 0.5F * c.no_load_current_a;
  const bool saw_frozen = in.saw_counts == last_saw_counts_ && cycle_.state() == CycleState::cut;
  if (saw_rail_.update(saw_rail, 3) || saw_low_.update(saw_low, fast_limits_.saw_low_ticks) ||
      saw_stuck_.update(saw_frozen, fast_limits_.saw_stuck_ticks) || !in.adc_ok) {
    faults_.raise(Fault::saw_current_sensor);
  }
  // The DC current at a rail: the lost-tachometer check and the take-over from the
  // backup both rely on it (an open one reads 0 A, mid-scale, and cannot be told).
  const bool armature_rail =
      in.armature_counts == 0 || in.armature_counts >= supervision::kRailHigh;
  if (armature_rail_.update(armature_rail, 3)) {
    faults_.raise(Fault::armature_current_sensor);
  }
  // Tachometer: at a rail, frozen while the drive pushes, no speed under a large current,
  // or running against the engaged direction. Frozen counts the charge the drive pushes
  // while the reading does not move by one count: the armature current above a quarter
  // of tach_lost_current_a, integrated. A live tachometer moves under that push (2 rpm
  // per tick at 10 A), so only a lost one or a stalled carriage stays. The charge limit,
  // kFrozenChargeAs, is what moves a live reading by some 60 rpm, so the drive's full
  // 80 A finds a frozen tachometer in 20 ms, before a carriage running blind in the entry
  // has left its feed limit far behind (docs/reliability.md). Consecutive ticks of a large
  // current alone miss it: unloaded, a carriage running blind reaches the voltage limit
  // and its current falls away within 0.3 s (it was never caught in a return).
  const bool tach_rail = in.tach_counts == 0 || in.tach_counts >= supervision::kRailHigh;
  const float pushing_a = 0.25F * c.tach_lost_current_a;
  // Both rules below judge the tachometer by the DC current: not while that is at a rail.
  const bool armature_ok = !armature_rail;
  if (in.tach_counts != last_tach_counts_ || !computer || !armature_ok) {
    tach_frozen_charge_as_ = 0.0F;
  } else {
    tach_frozen_charge_as_ +=
        control::max(0.0F, control::abs(in.armature_current_a) - pushing_a) * supervision::kTickS;
  }
  const bool tach_frozen = tach_frozen_charge_as_ > supervision::kFrozenChargeAs;
  const bool lost = armature_ok && control::abs(in.armature_current_a) > c.tach_lost_current_a &&
                    control::abs(in.speed_rpm) < c.standstill_rpm && computer;
  const Direction engaged = interlock_.engaged();
  // Frozen to the count through the entry, whose feed limit a carriage running blind
  // would break before the charge rule above notices (its current stays small). There
  // the feed is constant and low, so the tachometer's commutator ripple is well under
  // the 100 Hz the 5 ms sampling can see, and a live reading moves by a count within 1.5
  // ripple cycles (fast_limits). At cut speeds the ripple aliases to near DC and the
  // reading may stand still for longer while nothing is wrong (the no-false-trip run
  // found one at 755 rpm).
  // (The entry is the computer's: the backup has a state of its own.)
  const bool tach_still = in.tach_counts == last_tach_counts_ && engaged != Direction::none &&
                          cycle_.state() == CycleState::entry &&
                          ramp_.value_rpm() > 0.5F * fast_limits_.entry_rpm;
  const float backwards_rpm = 20.0F;
  const bool backwards = (engaged == Direction::forward && in.speed_rpm < -backwards_rpm) ||
                         (engaged == Direction::reverse && in.speed_rpm > backwards_rpm);
  if (tach_rail_.update(tach_rail, 3) || tach_frozen ||
      tach_lost_.update(lost, fast_limits_.tach_lost_ticks) ||
      tach_still_.update(tach_still, fast_limits_.tach_still_ticks) ||
      tach_backwards_.update(backwards, fast_limits_.backwards_ticks)) {
    faults_.raise(Fault::tachometer);
  }
  last_saw_counts_ = in.saw_counts;
  last_tach_counts_ = in.tach_counts;

  // Deadlines: this loop's own period, and the 40 ms loop answering in time. A tick
  // late because a parameter save stalled the CPU is excused (store_writes_).
  const std::uint32_t store_writes = store_writes_.load(std::memory_order_acquire);
  const bool store_stall = store_writes != last_store_writes_ || (store_writes & 1U) != 0U;
  last_store_writes_ = store_writes;
  if (!store_stall && last_tick_us_ >= 0 &&
      in.now_us - last_tick_us_ > kSpeedPeriod.count_us() * 3 / 2) {
    faults_.raise(Fault::loop_overrun);
    ++overruns_;
  }
  last_tick_us_ = in.now_us;
  const std::uint32_t load_seq = load_box_.sequence();
  load_stale_ticks_ = load_seq == last_load_seq_ ? load_stale_ticks_ + 1U : 0U;
  last_load_seq_ = load_seq;
  if (load_stale_ticks_ > 2U * kTicksPerWindow) {
    faults_.raise(Fault::loop_overrun);
    overruns_ += load_stale_ticks_ == 2U * kTicksPerWindow + 1U ? 1U : 0U;  // once per stall
  }

  // The causes the 5 ms loop watches itself, for the operator reset. A sensor at a rail
  // is seen at rest as well, so a reset cannot clear a sensor that is still open or
  // shorted.
  const std::uint32_t fast_mask = bit(Fault::emergency_stop) | bit(Fault::drive_not_ready) |
                                  bit(Fault::travel_limit) | bit(Fault::overcurrent) |
                                  bit(Fault::saw_current_sensor) | bit(Fault::tachometer) |
                                  bit(Fault::armature_current_sensor);
  std::uint32_t present = 0;
  present |= (saw_rail || !in.adc_ok) ? bit(Fault::saw_current_sensor) : 0U;
  present |= tach_rail ? bit(Fault::tachometer) : 0U;
  present |= armature_rail ? bit(Fault::armature_current_sensor) : 0U;
  present |= in.emergency_stop ? bit(Fault::emergency_stop) : 0U;
  present |= !in.drive_ready ? bit(Fault::drive_not_ready) : 0U;
  present |= (in.forward_limit || in.reverse_limit) ? bit(Fault::travel_limit) : 0U;
  present |= load_a > c.current_setpoint_a + c.overcurrent_margin_a ? bit(Fault::overcurrent) : 0U;
  faults_.set_causes(fast_mask, present);
  // Overrun and slow faults, and the sensor faults only motion shows (frozen, lost,
  // implausible): the cause is taken as gone once latched and reported; a reset then
  // tests again over the next ticks.
  const std::uint32_t transient_mask =
      bit(Fault::loop_overrun) | bit(Fault::log_face_missing) | bit(Fault::tail_sensor_disagree) |
      bit(Fault::parameters_defaulted) | bit(Fault::parameter_copy_damaged);
  faults_.set_causes(transient_mask, 0U);
}

inline std::uint32_t Firmware::slow_checks(const TickWindow& w) {
  const Config& c = load_config_;
  std::uint32_t causes = 0;
  const bool identifying = w.state == CycleState::entry || w.state == CycleState::cut;
  if (identifying && estimator_.health().consecutive_rejected >= c.estimator_reject_limit) {
    causes |= bit(Fault::estimator_unhealthy);
  }
  if (identifying && estimate_invalid_) {
    causes |= bit(Fault::estimator_unhealthy);
  }
  // A guard: the active tuner is always a configured one (start() falls back on the
  // defaults, which build; a rebuild swaps in only a spare that built), so this test
  // cannot be true and its branches are excluded from coverage.
  if (w.state == CycleState::cut &&                   // GCOVR_EXCL_BR_LINE: a guard (above)
      !tuners_[active_tuner_.load()].configured()) {  // GCOVR_EXCL_BR_LINE: a guard (above)
    causes |= bit(Fault::estimator_unhealthy);
  }
  if (remote_control_.load(std::memory_order_acquire) && supervision::is_active(w.state)) {
    const auto now_ms = static_cast<std::uint32_t>(w.time_us / 1000);
    const std::uint32_t silent_ms = now_ms - last_link_rx_ms_.load(std::memory_order_acquire);
    if (static_cast<float>(silent_ms) > c.link_timeout_s * 1000.0F) {
      causes |= bit(Fault::link_timeout);
    }
  }
  return causes;
}

}  // namespace firmware

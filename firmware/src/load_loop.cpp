// The 40 ms tick. Preempted by the 5 ms tick, never the other way round. As in the 5 ms
// tick, its parts are inlined into tick().
#include "firmware/load_loop.hpp"

#include "control/load_prediction.hpp"
#include "control/numeric.hpp"
#include "firmware/derived_config.hpp"
#include "firmware/seams.hpp"
#include "firmware/timing.hpp"

namespace firmware {
namespace {

constexpr float kDt = kLoadPeriod.as_seconds();
// The cut has ended when the load current stays under this share of the setpoint for
// kGoneWindows windows, once it had risen over kSeenShare of it.
constexpr float kGoneShare = 0.1F;
constexpr float kSeenShare = 0.25F;
constexpr std::uint32_t kGoneWindows = 3;
// The entry's batch counts the wood from this share of the setpoint (excited_in_wood).
constexpr float kWoodShare = 0.025F;

// Whether the saw shows the wood to the entry's batch; a NaN reading does not.
constexpr bool shows_wood(float load_a, float setpoint_a) {
  return load_a > kWoodShare * setpoint_a;
}
// A true-RMS converter filters the square of the current: its reading reaches 90 % of a
// step when 1 - e^(-t/tau) = 0.81, at t90 = 1.66 tau (docs/plant.md).
constexpr float kT90PerTimeConstant = 1.66F;

// The transducer's lag in the measure: none on the waveform path's cycles.
float transducer_lag_s(const LoadSample& s, const Config& c) {
  return s.lagging_measure ? c.current_t90_s / kT90PerTimeConstant : 0.0F;
}

// The lag from the feed to the load as the measure shows it: on a measure through the
// transducer, the load's and the transducer's in series, to first order.
float measured_lag_s(const LoadSample& s, const Config& c) {
  return s.load_lag_s + transducer_lag_s(s, c);
}

// The gullet limit (control/gullet_limit.hpp) as a speed, over the tallest cut from the
// blade to where it is two windows on at the feed limit: this window's bound and the
// speed loop's answer to it, on the largest log within the scanner's accuracy. The
// scanned log is a cone, so the height changes smoothly and slowly (1 % over that
// distance on a steep taper), and the feed follows a falling limit far inside its fall
// rate. 0: no limit, the pass's height not being known.
float gullet_rpm(const TickWindow& w, const Config& c) {
  const PassGeometry& g = w.pass;
  if (!g.offset_known) {
    return 0.0F;
  }
  const float ahead_m = c.max_cut_feed_m_min / 60.0F * 2.0F * kDt;
  const float height_cm =
      control::tallest_cut_cm(control::largest_within(g.log, c.scan_tolerance_cm), g.offset_cm,
                              w.cut_position_m, w.cut_position_m + ahead_m);
  const control::Blade<float> blade{c.blade_pitch_mm, c.gullet_area_mm2, c.blade_speed_m_s,
                                    c.gullet_fill};
  // The carriage runs up to 1 % over its reference where a knot's drag lets go, and the
  // reference follows the falling limit a window late: the bound is held that far under.
  constexpr float kTracking = 0.98F;
  return kTracking *
         rpm_from_m_min(control::gullet_feed_m_s(blade, height_cm) * 60.0F, c.feed_per_rpm_m_s);
}

}  // namespace

void FeedControl::set_limits(const Config& c) {
  pid_.set_limits(feed_limits(c));
}

// The feed limit, and the gullet's below it where it is known. The feed comes up to the
// gullet's bound as a planned move does, its rise shrinking with the gap: a speed PI
// that follows a ramp runs past where the ramp stops (5 % at the 2 m/s^2 of the feed's
// rise, measured on small-spruce), and past the gullet's bound is a spill.
control::OutputLimits<float> FeedControl::cut_limits(const Config& c) const {
  constexpr float kApproach = 0.4F;  // of the gap to the bound, per window
  control::OutputLimits<float> limits = feed_limits(c);
  if (gullet_rpm_ > 0.0F && gullet_rpm_ < limits.maximum) {
    limits.maximum = control::max(limits.minimum, gullet_rpm_);
    const float gap_rpm = limits.maximum - pid_.output();
    limits.max_rise =
        control::clamp(kApproach * gap_rpm, kApproach * limits.max_rise * 0.1F, limits.max_rise);
  }
  return limits;
}

// The entry guard: the entry feed is constant unless even it would overload the saw (a
// large hard log, a knot at the face). Then it comes down in proportion to the overload
// and, once the batch start has its K_j, to the feed that K_j allows: the current lags
// the feed by T_j, so the proportion alone comes too late to keep a 2x knot off the
// overcurrent trip. Never below the creep feed.
[[gnu::always_inline]] inline void FeedControl::step_entry(const LoadSample& s, const Config& c,
                                                           float estimate) {
  const float setpoint = s.setpoint_a;
  const float entry = entry_rpm(c);
  float guard_rpm = entry;
  // The load the entry feed settles to, I + T_j dI/dt: a knot at the face shows in it
  // a lag sooner than in the load itself.
  const float predicted_a =
      s.load_current_a +
      control::lag_rise_a(s.load_current_a, entry_previous_load_a_, s.load_lag_s, kDt);
  entry_previous_load_a_ = s.load_current_a;
  if (s.load_current_a > setpoint) {
    guard_rpm = entry * setpoint / control::max(s.load_current_a, predicted_a);
    if (estimator_.health().phase == identification::EstimatorPhase::tracking &&
        !estimate_invalid_) {
      guard_rpm = control::min(guard_rpm, setpoint / estimate);
    }
  }
  feed_rpm_ = control::max(rpm_from_m_min(c.creep_feed_m_min, c.feed_per_rpm_m_s), guard_rpm);
}

[[gnu::always_inline]] inline void FeedControl::step_cut(const TickWindow& w, const LoadSample& s,
                                                         const Config& c, float estimate,
                                                         float kj_before,
                                                         control::SelfTuner<float>& tuner) {
  const float error = s.setpoint_a - s.load_current_a;
  pid_.set_limits(cut_limits(c));
  if (s.previous != CycleState::cut) {
    // Bumpless: the PID continues from the feed the carriage has now.
    pid_.switch_in(w.speed_reference_rpm, error);
    first_rise_ = true;
  }
  // A fixed K_j makes this the non-adaptive loop a mill would otherwise have.
  const float kj = c.fixed_kj_a_per_rpm > 0.0F ? c.fixed_kj_a_per_rpm : estimate;
  coefficients_ = tuner.tune(kj).coefficients;
  if (c.monitor_only) {
    // Monitor only: a fixed feed; the PID tracks it so leaving the mode is bumpless.
    feed_rpm_ = control::min(rpm_from_m_min(c.monitor_feed_m_min, c.feed_per_rpm_m_s),
                             pid_.limits().maximum);
    pid_.switch_in(feed_rpm_, error);
  } else {
    feed_rpm_ = pid_.step(error, coefficients_);
    first_rise(s, c, error, estimate);
    back_off(s, c, error, kj_before, estimate);
  }
}

// The cut's first rise from the entry feed, on a measure through a transducer slower than
// a mains cycle (`current_t90_s`): until the load has come up to the setpoint band, the
// PID may not take the feed past the one the estimate allows. That measure shows the load
// 60 ms late, so a PID that waits to see the setpoint runs past it (paper-fig6: to
// 50 m/min of the oracle's 38, and 21.4 A). A measure without that lag (the waveform
// path's cycles, an ideal transducer) reaches the setpoint sooner without the cap: the
// estimate at the cut's start is a few percent off, and the cap then holds the feed
// where the load creeps up to the setpoint only through its own lag.
[[gnu::always_inline]] inline void FeedControl::first_rise(const LoadSample& s, const Config& c,
                                                           float error, float kj) {
  constexpr float kMainsCycleS = 0.02F;
  if (!first_rise_ || !s.lagging_measure || !(c.current_t90_s > kMainsCycleS)) {
    return;
  }
  if (s.load_current_a > s.setpoint_a * (1.0F - c.backoff_margin) || !(kj > 0.0F)) {
    first_rise_ = false;
    return;
  }
  const float allowed_rpm = s.setpoint_a / kj;
  if (feed_rpm_ > allowed_rpm) {
    pid_.switch_in(allowed_rpm, error);
    feed_rpm_ = pid_.output();
  }
}

// The fast back-off (control/load_back_off.hpp) takes the feed from the PID through a
// knot, and the PID continues from where it leaves it. Not in monitor-only mode, whose
// feed is the operator's. On a measure through the transducer its prediction looks
// through the transducer's lag as well as the load's: the two in series, to first order.
[[gnu::always_inline]] inline void FeedControl::back_off(const LoadSample& s, const Config& c,
                                                         float error, float kj_before, float kj) {
  if (s.previous != CycleState::cut) {
    back_off_.reset();
  }
  if (!(c.backoff_margin > 0.0F)) {
    return;
  }
  const float lag_s = measured_lag_s(s, c);
  const control::BackOffDecision<float> d =
      back_off_.step({s.load_current_a, s.setpoint_a, c.current_setpoint_a + c.overcurrent_margin_a,
                      s.speed_rpm, s.seen_rpm, kj_before, kj, lag_s, kDt, c.backoff_margin,
                      estimator_.health().status == identification::EstimatorStatus::ok ||
                          estimator_.health().status == identification::EstimatorStatus::clamped,
                      s.lagging_measure, c.backoff_speed_delay});
  if (d.engaged || (d.ceiling_rpm > 0.0F && d.ceiling_rpm < feed_rpm_)) {
    pid_.switch_in(d.engaged ? d.feed_rpm : d.ceiling_rpm, error);
    feed_rpm_ = pid_.output();
  }
}

// The batch start waits for the entry's step to settle, kSettleLags lags into the wood:
// on a settled load the model's pole drops out of the batch (y - a y = (1 - a) K n for
// y = K n, whatever a), so a lag the model does not have, the transducer's, biases it
// no more. The entry's 0.15 m at 8 m/min leave the eight rows room after it.
//
// In the entry the saw must show the wood as well (kWoodShare of the setpoint, 0.45 A at
// 17.9 A, where the entry feed in the smallest log loads it by a few amperes, an opening
// cut's sliver by a fraction of one, and the air by the current's noise, 0.07 A in a 40 ms
// mean): a plane that enters an unscanned log partway along is in air where the face says
// wood, and a batch on the air, or on the load's first rise out of it, would take K_j as
// nil or too low. Waiting for a taller sliver (5 %) cost an opening cut 1.6 s more at the
// entry feed, and took its K_j the worse (0.28 against 0.12 relative RMS error on
// opening-cuts pass 1; docs/bench.md, "Opening cuts").
[[gnu::always_inline]] inline bool FeedControl::excited_in_wood(const TickWindow& w,
                                                                const LoadSample& s) {
  constexpr float kSettleLags = 3.0F;
  if (s.state != CycleState::entry || !w.cutting) {
    return w.cutting;
  }
  ++entry_windows_in_wood_;
  const bool settled =
      static_cast<float>(entry_windows_in_wood_) * kDt > kSettleLags * s.load_lag_s;
  // Settled by the count, yet nothing to cut before the estimate is in: air, so the count
  // starts again, and the wood, when it comes, settles before its rows count. Once in,
  // a reading that falls is the supervisor's (a rejected window), not air.
  const bool identified = estimator_.health().phase == identification::EstimatorPhase::tracking;
  if (settled && !identified && !shows_wood(s.load_current_a, s.setpoint_a)) {
    entry_windows_in_wood_ = 0;
    return false;
  }
  return settled;
}

void FeedControl::step(const TickWindow& w, const LoadSample& s, const Config& c,
                       control::SelfTuner<float>& tuner) {
  if (s.state == CycleState::entry && s.previous != CycleState::entry) {
    identification::KjEstimatorConfig<float> e = estimator_config(c);
    if (c.identify_lags) {
      e.load_time_constant_s = s.load_lag_s;  // as identified at the entries before
    }
    estimator_ = identification::KjEstimator<float>(e);
    entry_windows_in_wood_ = 0;
    entry_previous_load_a_ = s.load_current_a;
  }
  float estimate = estimator_.kj_a_per_rpm();
  const float kj_before = estimate;
  if (in_wood(s.state)) {
    estimator_.update({s.load_current_a, s.speed_rpm}, {excited_in_wood(w, s), w.saturated});
    estimate = seams::estimate_in_use(estimator_.kj_a_per_rpm());
  }
  // An estimate that is not a positive number is a computation fault (a corrupted word,
  // an FPU fault): it is never used, and the supervisor hands over to the backup.
  estimate_invalid_ = !control::is_finite(estimate) || !(estimate > 0.0F);
  gullet_rpm_ = gullet_rpm(w, c);
  if (s.state == CycleState::cut) {
    step_cut(w, s, c, estimate, kj_before, tuner);
  } else if (s.state == CycleState::entry) {
    step_entry(s, c, estimate);
  } else {
    feed_rpm_ = w.speed_reference_rpm;
  }
}

bool BoardTracker::track(const TickWindow& w, const LoadSample& s, const Config& c, float kj,
                         BoardRecord& finished) {
  const bool in_cut = w.cutting && (s.state == CycleState::entry || s.state == CycleState::cut);
  if (in_cut) {
    if (windows_ == 0) {
      board_ = BoardRecord{};
      board_.min_feed_m_min = 1e9F;
      feed_sum_ = current_sum_ = kj_sum_ = 0.0F;
    }
    const float feed = m_min_from_rpm(w.speed_reference_rpm, c.feed_per_rpm_m_s);
    ++windows_;
    feed_sum_ += feed;
    current_sum_ += s.load_current_a;
    kj_sum_ += kj;
    board_.min_feed_m_min = control::min(board_.min_feed_m_min, feed);
    board_.peak_current_a = control::max(board_.peak_current_a, s.load_current_a);
    board_.max_kj_a_per_rpm = control::max(board_.max_kj_a_per_rpm, kj);
    board_.faults |= w.faults;
  }
  bool done = false;
  if (s.state == CycleState::tail_stop && s.previous == CycleState::cut && windows_ > 0) {
    const auto n = static_cast<float>(windows_);
    board_.number = w.boards;
    board_.length_m = w.last_board_length_m;
    board_.cut_time_s = n * kDt;
    board_.mean_feed_m_min = feed_sum_ / n;
    board_.mean_current_a = current_sum_ / n;
    board_.mean_kj_a_per_rpm = kj_sum_ / n;
    finished = board_;
    done = true;
    windows_ = 0;
  }
  if (!in_cut && s.state != CycleState::tail_stop) {
    windows_ = 0;
  }
  return done;
}

LoadLoop::LoadLoop(const LoadIo& io, const Ends& ends) : io_(io), ends_(ends) {}

void LoadLoop::start() {
  config_ = ends_.config.view().config;
  config_sequence_ = ends_.config.sequence();
  meter_.start(config_);
  machine_.start(config_);
  reading_ = {0.0F,
              config_.current_setpoint_a,
              identification::LoadMeasure::linearised,
              config_.no_load_current_a,
              {identification::LoadMeasure::linearised, config_.no_load_current_a,
               config_.no_load_power_factor, config_.current_base_a}};
  ends_.load.publish(LoadOutput{});
}

[[gnu::always_inline]] inline void LoadLoop::adopt_config() {
  if (!ends_.config.fresh(config_sequence_)) {
    return;
  }
  config_ = ends_.config.view().config;
  feed_.set_limits(config_);
}

// The answer to the 5 ms loop. "Current gone" is the tail cross-check: gone means it was
// there, only once the current has built up in this stretch of the cut (a cut resumed
// from a hold starts from standstill at no-load), and only past the entry.
[[gnu::always_inline]] inline LoadOutput LoadLoop::answer(const TickWindow& w, const LoadSample& s,
                                                          std::uint32_t causes) {
  const float setpoint = reading_.setpoint_a;
  const bool cut_deep_enough = w.cut_position_m > config_.entry_length_m;
  current_seen_in_cut_ = w.state == CycleState::cut &&
                         (current_seen_in_cut_ || s.load_current_a > kSeenShare * setpoint);
  low_current_windows_ =
      (current_seen_in_cut_ && cut_deep_enough && s.load_current_a < kGoneShare * setpoint)
          ? low_current_windows_ + 1U
          : 0U;
  LoadOutput out{};
  out.feed_rpm = feed_.feed_rpm();
  out.estimator_ready =
      feed_.estimator().health().phase == identification::EstimatorPhase::tracking;
  out.current_gone = low_current_windows_ >= kGoneWindows;
  out.cutting_current = s.load_current_a > kSeenShare * setpoint;
  out.faint_load = !shows_wood(s.load_current_a, setpoint);
  out.slow_causes = causes;
  out.window = w.number;
  out.cut_braking_m_s2 = machine_.braking_m_s2(config_);
  out.drive_rpm_per_s_per_a = machine_.lags().acceleration_rpm_per_s_per_a;
  out.backing_off = feed_.backing_off();
  out.watch = {.armed = in_wood(w.state) && config_.backoff_margin > 0.0F &&
                        !config_.monitor_only && !feed_.estimate_invalid(),
               .transducer = s.lagging_measure,
               .measure = identification::terms_of(reading_.config),
               .setpoint_a = s.setpoint_a,
               .kj_a_per_rpm = feed_.estimator().kj_a_per_rpm(),
               .load_lag_s = s.load_lag_s,
               .transducer_lag_s = transducer_lag_s(s, config_),
               .margin = config_.backoff_margin};
  return out;
}

[[gnu::always_inline]] inline std::uint32_t LoadLoop::supervise(const TickWindow& w,
                                                                const LoadSample& s,
                                                                float mean_square_a2) {
  // The overload level is the configured setpoint's, not the override's: an operator who
  // slows the saw has not made the motor weaker.
  const ProtectionInputs p{.state = w.state,
                           .mean_square_current_a2 = mean_square_a2,
                           .load_a = s.load_current_a,
                           .overload_a = reading_.setpoint_a + config_.overcurrent_margin_a,
                           .feed_rpm = w.speed_reference_rpm,
                           .latched = w.faults};
  const std::uint32_t protection = protection_.judge(p, config_, kDt);
  const auto now_ms = static_cast<std::uint32_t>(w.time_us / 1000);
  const SlowCheckInputs in{.state = w.state,
                           .consecutive_rejected = feed_.estimator().health().consecutive_rejected,
                           .estimate_invalid = feed_.estimate_invalid(),
                           .tuner_configured = ends_.tuner.active().configured(),
                           .remote_control = ends_.remote_control.load(),
                           .link_silent_ms = now_ms - ends_.link_activity_ms.load()};
  return slow_causes(in, config_) | protection;
}

[[gnu::always_inline]] inline void LoadLoop::publish_telemetry(const TickWindow& w,
                                                               float load_current_a) {
  const control::PidCoefficients<float>& p = feed_.coefficients();
  TelemetryRecord r{};
  r.time_us = w.time_us;
  r.state = w.state;
  r.position_m = w.position_m;
  r.feed_m_min = m_min_from_rpm(w.speed_reference_rpm, config_.feed_per_rpm_m_s);
  r.load_current_a = load_current_a;
  r.setpoint_a = after_override(reading_.setpoint_a, config_);
  r.kj_a_per_rpm = feed_.estimator().kj_a_per_rpm();
  r.p0 = p.p0;
  r.p1 = p.p1;
  r.p2 = p.p2;
  r.faults = w.faults;
  r.no_load_current_a = reading_.no_load_current_a;
  r.measure = static_cast<std::uint8_t>(reading_.measure);
  r.load_lag_s = machine_.lags().load_lag_s;
  r.speed_lag_s = machine_.lags().speed_lag_s;
  r.gullet_feed_m_min = m_min_from_rpm(feed_.gullet_limit_rpm(), config_.feed_per_rpm_m_s);
  ends_.telemetry.push(r);
}

// The window's mean speed as the measure sees it (control/seen_speed.hpp).
[[gnu::always_inline]] inline float LoadLoop::see_speed(const TickWindow& w, const LoadSample& s) {
  float seen = 0.0F;
  for (const TickSample& sample : w.samples) {
    seen += seen_speed_.step(sample.speed_rpm, s.load_lag_s, transducer_lag_s(s, config_),
                             kSpeedPeriod.as_seconds());
  }
  return seen / static_cast<float>(kTicksPerWindow);
}

void LoadLoop::tick() {
  const std::int64_t start_us = io_.clock.now().since_boot().count_us();
  adopt_config();
  TickWindow w{};
  std::uint32_t sequence = 0;
  const bool whole = ends_.window.read(w, sequence);
  std::uint32_t causes = deadlines_.check(w, whole, ends_.store_writes.load());
  float saw = 0.0F;
  float saw_squared = 0.0F;
  float speed = 0.0F;
  for (const TickSample& sample : w.samples) {
    saw += sample.saw_current_a;
    saw_squared += sample.saw_current_a * sample.saw_current_a;
    speed += sample.speed_rpm;
  }
  saw /= static_cast<float>(kTicksPerWindow);
  saw_squared /= static_cast<float>(kTicksPerWindow);
  speed /= static_cast<float>(kTicksPerWindow);
  const LoadMeter::Reading m = meter_.measure(w, saw, config_);
  reading_ = m;
  LoadSample s{w.state,
               previous_state_,
               m.load_a,
               speed,
               after_override(m.setpoint_a, config_),
               machine_.lags().load_lag_s,
               m.measure != identification::LoadMeasure::waveform,
               0.0F};
  s.seen_rpm = see_speed(w, s);
  feed_.step(w, s, config_, ends_.tuner.active());
  machine_.observe(w, m.load_a, speed, config_);
  causes |= supervise(w, s, saw_squared);
  ends_.load.publish(answer(w, s, causes));
  BoardRecord finished{};
  if (board_.track(w, s, config_, feed_.estimator().kj_a_per_rpm(), finished)) {
    ends_.boards.push(finished);
  }
  publish_telemetry(w, s.load_current_a);
  previous_state_ = w.state;
  // The watchdog is fed only when both loops have run in their windows.
  if (deadlines_.finish(io_.clock.now().since_boot().count_us() - start_us)) {
    io_.watchdog.service();
  }
}

}  // namespace firmware

// The 40 ms tick: the saw current over the last eight 5 ms samples, identification,
// self-tuning, the load-current PID, slow supervision (supervisor.cpp), telemetry and the watchdog.
#include "control/numeric.hpp"
#include "firmware/firmware.hpp"
#include "firmware/seams.hpp"
#include "supervisor.hpp"

namespace firmware {
namespace {

constexpr float kDt = kLoadPeriod.as_seconds();

// The blade is surely out of the wood, and the saw turns: the current is its no-load.
bool idling(CycleState s) {
  return s == CycleState::idle || s == CycleState::approach || s == CycleState::set_next_board;
}

}  // namespace

identification::KjEstimatorConfig<float> estimator_config(const Config& c) {
  identification::KjEstimatorConfig<float> e;
  e.sample_period_s = kDt;
  e.load_time_constant_s = c.load_time_constant_s;
  e.initial_samples = static_cast<int>(c.entry_samples);
  e.forgetting_factor = c.forgetting_factor;
  e.kj_min_a_per_rpm = c.kj_min_a_per_rpm;
  e.kj_max_a_per_rpm = c.kj_max_a_per_rpm;
  e.kj_initial_a_per_rpm = c.kj_initial_a_per_rpm;
  e.min_speed_rpm = rpm_from_m_min(c.excitation_min_feed_m_min, c.feed_per_rpm_m_s);
  e.form = c.paper_literal_model ? identification::ModelForm::paper_literal
                                 : identification::ModelForm::zero_order_hold;
  return e;
}

control::OutputLimits<float> feed_limits(const Config& c) {
  const float k1 = c.feed_per_rpm_m_s;
  const float override = c.feed_override_percent / 100.0F;
  const float low = rpm_from_m_min(c.min_cut_feed_m_min, k1);
  const float high = control::max(low, rpm_from_m_min(c.max_cut_feed_m_min * override, k1));
  return {low, high, rpm_from_m_min(c.feed_rise_m_min_per_s * kDt, k1),
          rpm_from_m_min(c.feed_fall_m_min_per_s * kDt, k1)};
}

void Firmware::adopt_config_for_load() {
  if (config_box_.sequence() == load_config_seq_) {
    return;
  }
  load_config_seq_ = config_box_.sequence();
  load_config_ = config_box_.view().config;
  load_pid_.set_limits(feed_limits(load_config_));
}

void Firmware::run_identification_and_control(const TickWindow& w, float load_current_a,
                                              float speed_rpm) {
  const Config& c = load_config_;
  const CycleState s = w.state;
  const bool new_entry = s == CycleState::entry && previous_state_ != CycleState::entry;
  if (new_entry) {
    estimator_ = identification::KjEstimator<float>(estimator_config(c));
  }
  float estimate = estimator_.kj_a_per_rpm();
  if (s == CycleState::entry || s == CycleState::cut) {
    estimator_.update({load_current_a, speed_rpm}, {w.cutting, w.saturated});
    estimate = seams::estimate_in_use(estimator_.kj_a_per_rpm());
  }
  // An estimate that is not a positive number is a computation fault (a corrupted word,
  // an FPU fault): it is never used, and the supervisor hands over to the backup.
  estimate_invalid_ = !control::is_finite(estimate) || !(estimate > 0.0F);
  const float setpoint = c.current_setpoint_a * c.feed_override_percent / 100.0F;
  const float error = setpoint - load_current_a;
  if (s == CycleState::cut) {
    if (previous_state_ != CycleState::cut) {
      // Bumpless: the PID continues from the feed the carriage has now.
      load_pid_.set_limits(feed_limits(c));
      load_pid_.switch_in(w.speed_reference_rpm, error);
    }
    // A fixed K_j makes this the non-adaptive loop a mill would otherwise have.
    const float kj = c.fixed_kj_a_per_rpm > 0.0F ? c.fixed_kj_a_per_rpm : estimate;
    const auto tuned = tuners_[active_tuner_.load(std::memory_order_acquire)].tune(kj);
    coefficients_ = tuned.coefficients;
    if (c.monitor_only) {
      // Monitor only: a fixed feed; the PID tracks it so leaving the mode is bumpless.
      feed_rpm_ = control::min(rpm_from_m_min(c.monitor_feed_m_min, c.feed_per_rpm_m_s),
                               load_pid_.limits().maximum);
      load_pid_.switch_in(feed_rpm_, error);
    } else {
      feed_rpm_ = load_pid_.step(error, coefficients_);
    }
  } else if (s == CycleState::entry) {
    // The entry guard: the entry feed is constant unless even it would overload the saw
    // (a large hard log, a knot at the face). Then it comes down in proportion to the
    // overload and, once the batch start has its K_j, to the feed that K_j allows: the
    // current lags the feed by T_j, so the proportion alone comes too late to keep a 2x
    // knot off the overcurrent trip. Never below the creep feed.
    const float k1 = c.feed_per_rpm_m_s;
    const float entry_rpm = rpm_from_m_min(control::min(c.entry_feed_m_min, 8.0F), k1);
    float guard_rpm = entry_rpm;
    if (load_current_a > setpoint) {
      guard_rpm = entry_rpm * setpoint / load_current_a;
      if (estimator_.health().phase == identification::EstimatorPhase::tracking &&
          !estimate_invalid_) {
        guard_rpm = control::min(guard_rpm, setpoint / estimate);
      }
    }
    feed_rpm_ = control::max(rpm_from_m_min(c.creep_feed_m_min, k1), guard_rpm);
  } else {
    feed_rpm_ = w.speed_reference_rpm;
  }
}

void Firmware::track_board(const TickWindow& w, float load_current_a, float feed_rpm, float kj) {
  const Config& c = load_config_;
  const bool in_cut = w.cutting && (w.state == CycleState::entry || w.state == CycleState::cut);
  if (in_cut) {
    if (board_windows_ == 0) {
      board_ = BoardRecord{};
      board_.min_feed_m_min = 1e9F;
      board_feed_sum_ = board_current_sum_ = board_kj_sum_ = 0.0F;
    }
    const float feed = m_min_from_rpm(feed_rpm, c.feed_per_rpm_m_s);
    ++board_windows_;
    board_feed_sum_ += feed;
    board_current_sum_ += load_current_a;
    board_kj_sum_ += kj;
    board_.min_feed_m_min = control::min(board_.min_feed_m_min, feed);
    board_.peak_current_a = control::max(board_.peak_current_a, load_current_a);
    board_.max_kj_a_per_rpm = control::max(board_.max_kj_a_per_rpm, kj);
    board_.faults |= w.faults;
  }
  if (w.state == CycleState::tail_stop && previous_state_ == CycleState::cut &&
      board_windows_ > 0) {
    const auto n = static_cast<float>(board_windows_);
    board_.number = w.boards;
    board_.length_m = w.last_board_length_m;
    board_.cut_time_s = n * kDt;
    board_.mean_feed_m_min = board_feed_sum_ / n;
    board_.mean_current_a = board_current_sum_ / n;
    board_.mean_kj_a_per_rpm = board_kj_sum_ / n;
    board_records_.push(board_);
    board_windows_ = 0;
  }
  if (!in_cut && w.state != CycleState::tail_stop) {
    board_windows_ = 0;
  }
}

void Firmware::publish_telemetry(const TickWindow& w, float load_current_a) {
  const Config& c = load_config_;
  TelemetryRecord r{};
  r.time_us = w.time_us;
  r.state = w.state;
  r.position_m = w.position_m;
  r.feed_m_min = m_min_from_rpm(w.speed_reference_rpm, c.feed_per_rpm_m_s);
  r.load_current_a = load_current_a;
  r.setpoint_a = c.current_setpoint_a * c.feed_override_percent / 100.0F;
  r.kj_a_per_rpm = estimator_.kj_a_per_rpm();
  r.p0 = coefficients_.p0;
  r.p1 = coefficients_.p1;
  r.p2 = coefficients_.p2;
  r.faults = w.faults;
  telemetry_.push(r);
}

void Firmware::load_tick() {
  const std::int64_t start_us = io_.clock.now().since_boot().count_us();
  adopt_config_for_load();
  TickWindow w{};
  std::uint32_t sequence = 0;
  std::uint32_t causes = 0;
  if (!window_box_.read(w, sequence)) {
    causes |= bit(Fault::loop_overrun);  // the 5 ms loop kept writing: cannot happen in time
  }
  if (overran_) {
    causes |= bit(Fault::loop_overrun);  // the previous tick took more than half its period
    overran_ = false;
  }
  // Exactly one new window per 40 ms tick; a repeat or a gap is a missed deadline,
  // unless a parameter save stalled the CPU (store_writes_): the two loops' ticks then
  // come out of their phase, and two windows later they are back in it.
  const std::uint32_t store_writes = store_writes_.load(std::memory_order_acquire);
  if (store_writes != load_store_writes_ || (store_writes & 1U) != 0U) {
    stall_excused_windows_ = 2;
  }
  load_store_writes_ = store_writes;
  const bool stall_excused = stall_excused_windows_ > 0U;
  stall_excused_windows_ -= stall_excused ? 1U : 0U;
  if (!stall_excused && window_seen_ && w.number != last_window_number_ + 1U) {
    causes |= bit(Fault::loop_overrun);
  }
  const std::uint32_t ticks_between = w.ticks - last_window_ticks_;
  const bool both_loops_ran = window_seen_ && w.number == last_window_number_ + 1U &&
                              ticks_between + 1U >= kTicksPerWindow &&
                              ticks_between <= kTicksPerWindow + 1U;
  window_seen_ = true;
  last_window_number_ = w.number;
  last_window_ticks_ = w.ticks;

  float saw = 0.0F;
  float speed = 0.0F;
  for (const TickSample& sample : w.samples) {
    saw += sample.saw_current_a;
    speed += sample.speed_rpm;
  }
  saw /= static_cast<float>(kTicksPerWindow);
  speed /= static_cast<float>(kTicksPerWindow);
  // Measure the no-load current while the blade is surely out of the wood: the saw's
  // I0 drifts with temperature and belt tension, and a 0.3 A error is 8 % of K_j at the
  // entry. The estimate is bounded to +-25 % of the configured value.
  const float configured_i0 = load_config_.no_load_current_a;
  if (idling(w.state)) {
    constexpr float kI0Smoothing = 0.04F;  // about 1 s
    no_load_current_a_ += kI0Smoothing * (saw - no_load_current_a_);
  }
  no_load_current_a_ =
      control::clamp(no_load_current_a_, 0.75F * configured_i0, 1.25F * configured_i0);
  const float load_current_a = saw - no_load_current_a_;

  run_identification_and_control(w, load_current_a, speed);
  causes |= slow_checks(w);
  const float setpoint = load_config_.current_setpoint_a;
  const bool cut_deep_enough = w.cut_position_m > load_config_.entry_length_m;
  // Gone means it was there: only once the current has built up in this stretch of the
  // cut. A cut resumed from a hold starts from standstill at no-load, and counting at
  // once ended it 0.9 m into the log (found by tests/fuzz/fuzz_operator_link.cpp).
  current_seen_in_cut_ =
      w.state == CycleState::cut && (current_seen_in_cut_ || load_current_a > 0.25F * setpoint);
  low_current_windows_ =
      (current_seen_in_cut_ && cut_deep_enough && load_current_a < 0.1F * setpoint)
          ? low_current_windows_ + 1U
          : 0U;
  const bool gone = low_current_windows_ >= 3U;

  LoadOutput out{};
  out.feed_rpm = feed_rpm_;
  out.estimator_ready = estimator_.health().phase == identification::EstimatorPhase::tracking;
  out.current_gone = gone;
  out.cutting_current = load_current_a > 0.25F * setpoint;
  out.slow_causes = causes;
  out.window = w.number;
  load_box_.publish(out);

  track_board(w, load_current_a, w.speed_reference_rpm, estimator_.kj_a_per_rpm());
  publish_telemetry(w, load_current_a);
  previous_state_ = w.state;

  // The watchdog is fed only when both loops have run in their windows.
  const std::int64_t spent_us = io_.clock.now().since_boot().count_us() - start_us;
  overran_ = spent_us >= kLoadPeriod.count_us() / 2;
  if (both_loops_ran && !overran_) {
    io_.watchdog.service();
  }
}

}  // namespace firmware

#include "firmware/machine_identifier.hpp"

#include "control/speed_loop_design.hpp"
#include "firmware/timing.hpp"

namespace firmware {
namespace {

using identification::FitResult;
using identification::FitStatus;

constexpr float kWindowS = kLoadPeriod.as_seconds();
constexpr float kTickS = kSpeedPeriod.as_seconds();
// Fewer rows than these, and the move was too short to say anything.
constexpr std::uint32_t kMinEntryRows = 6;
constexpr std::uint32_t kMinApproachRows = 40;
// The regressors must not be collinear beyond a correlation of 0.9995.
constexpr float kMinDecorrelation = 1e-3F;
// What a saw and a carriage can physically be. A value outside is a failed fit.
constexpr float kMinLoadLagS = 0.02F;
constexpr float kMaxLoadLagS = 1.0F;
constexpr float kMinAccelerationRpmPerSPerA = 5.0F;
constexpr float kMaxAccelerationRpmPerSPerA = 1000.0F;
constexpr float kMinSpeedLagS = 0.005F;
constexpr float kMaxSpeedLagS = 0.5F;
// The approach is fitted from this speed on: below it the breakaway friction holds.
constexpr float kBreakawayRpm = 20.0F;

// A running mean over the last kMemory fits (exact for the first ones).
float averaged(float estimate, float fit, std::uint32_t fits) {
  const std::uint32_t n = fits < MachineIdentifier::kMemory ? fits : MachineIdentifier::kMemory;
  return estimate + (fit - estimate) / static_cast<float>(n);
}

}  // namespace

float MachineIdentifier::braking_m_s2(const Config& c) const {
  if (lags_.speed_fits == 0U) {
    return 0.0F;
  }
  return (1.0F - kBrakingReserve) * lags_.acceleration_rpm_per_s_per_a *
         c.armature_current_limit_a * c.feed_per_rpm_m_s;
}

void MachineIdentifier::start(const Config& c) {
  lags_ = {c.load_time_constant_s,  c.speed_loop_time_constant_s, 0.0F, 0U, 0U,
           FitStatus::too_few_rows, FitStatus::too_few_rows};
  entry_fit_.reset();
  approach_fit_.reset();
  entry_windows_ = 0;
  load_row_pending_ = false;
  approach_started_ = false;
  previous_state_ = CycleState::idle;
}

void MachineIdentifier::observe(const TickWindow& w, float load_a, float speed_rpm,
                                const Config& c) {
  // An opening cut's entry meets a chord that grows from nothing: its load's rise is the
  // taper's, not the lag's, and would read as a lag several times the true one.
  const bool opening_cut = w.pass.wood_from_m > 0.0F;
  if (w.state == CycleState::entry && w.cutting && !opening_cut) {
    observe_entry(load_a, speed_rpm);
  } else if (previous_state_ == CycleState::entry) {
    // Only an entry that went on into the cut is whole; a hold or a fault ends it short.
    if (w.state == CycleState::cut && !opening_cut) {
      finish_entry();
    }
    entry_fit_.reset();
    entry_windows_ = 0;
    load_row_pending_ = false;
  }
  if (w.state == CycleState::approach && w.computer_in_control) {
    observe_approach(w);
  } else if (previous_state_ == CycleState::approach) {
    if (w.state == CycleState::entry) {
      finish_approach(c);
    }
    approach_fit_.reset();
    approach_started_ = false;
  }
  previous_state_ = w.state;
}

// The window means are integrals over their window, exactly; the value at a window's
// end is taken as the mean of the windows either side of it, so each row waits a window.
void MachineIdentifier::observe_entry(float load_a, float speed_rpm) {
  ++entry_windows_;
  if (entry_windows_ == 3U) {
    start_load_a_ = 0.5F * (previous_load_a_ + load_a);
  } else if (entry_windows_ > 3U) {
    const float end_load_a = 0.5F * (previous_load_a_ + load_a);
    entry_fit_.add(load_integral_a_s_, speed_integral_rpm_s_, -(end_load_a - start_load_a_));
  }
  if (entry_windows_ >= 3U) {
    load_integral_a_s_ = (entry_windows_ == 3U ? 0.0F : load_integral_a_s_) + load_a * kWindowS;
    speed_integral_rpm_s_ =
        (entry_windows_ == 3U ? 0.0F : speed_integral_rpm_s_) + speed_rpm * kWindowS;
  }
  previous_load_a_ = load_a;
}

void MachineIdentifier::finish_entry() {
  const FitResult<float> fit = entry_fit_.solve(kMinEntryRows, kMinDecorrelation);
  lags_.last_load = fit.status;
  const bool physical =
      fit.theta1 > 0.0F && fit.theta2 >= kMinLoadLagS && fit.theta2 <= kMaxLoadLagS;
  if (fit.status != FitStatus::ok) {
    return;
  }
  if (!physical) {
    lags_.last_load = FitStatus::out_of_range;
    return;
  }
  ++lags_.load_fits;
  lags_.load_lag_s = averaged(lags_.load_lag_s, fit.theta2, lags_.load_fits);
}

void MachineIdentifier::observe_approach(const TickWindow& w) {
  for (const TickSample& s : w.samples) {
    if (!approach_started_) {
      if (s.speed_rpm > kBreakawayRpm) {
        approach_started_ = true;
        approach_samples_ = 0;
        approach_start_rpm_ = s.speed_rpm;
        current_integral_a_s_ = 0.0F;
        previous_armature_a_ = s.armature_current_a;
      }
      continue;
    }
    ++approach_samples_;
    current_integral_a_s_ += 0.5F * (previous_armature_a_ + s.armature_current_a) * kTickS;
    previous_armature_a_ = s.armature_current_a;
    const float elapsed_s = static_cast<float>(approach_samples_) * kTickS;
    approach_fit_.add(s.speed_rpm - approach_start_rpm_, current_integral_a_s_, -elapsed_s);
  }
}

void MachineIdentifier::finish_approach(const Config& c) {
  const FitResult<float> fit = approach_fit_.solve(kMinApproachRows, kMinDecorrelation);
  lags_.last_speed = fit.status;
  if (fit.status != FitStatus::ok) {
    return;
  }
  const float km = fit.theta1;
  const control::RiseTime<float> rise = control::closed_loop_rise_time<float>(
      {km, c.drive_small_lag_s}, {c.speed_pi_gain_a_per_rpm, c.speed_pi_integral_time_s, true},
      kTickS);
  if (km < kMinAccelerationRpmPerSPerA || km > kMaxAccelerationRpmPerSPerA || !rise.valid ||
      rise.time_s < kMinSpeedLagS || rise.time_s > kMaxSpeedLagS) {
    lags_.last_speed = FitStatus::out_of_range;
    return;
  }
  ++lags_.speed_fits;
  const float previous_km = lags_.speed_fits == 1U ? km : lags_.acceleration_rpm_per_s_per_a;
  lags_.acceleration_rpm_per_s_per_a = averaged(previous_km, km, lags_.speed_fits);
  lags_.speed_lag_s = averaged(lags_.speed_lag_s, rise.time_s, lags_.speed_fits);
}

}  // namespace firmware

#include "bench/speed_lag_truth.hpp"

#include <cmath>

#include "control/incremental_pi.hpp"
#include "plant_sim/saw_load.hpp"
#include "plant_sim/sawmill.hpp"

namespace bench {
namespace {

constexpr double kPlantStepS = plant_sim::kStepS;
constexpr int kStepsPerTick = 10;  // the 5 ms speed loop
constexpr double kSettleS = 2.0;
constexpr double kMeasureS = 1.0;
constexpr double kStepFraction = 0.1;
constexpr double kLevel = 0.63;

// The first time a rising step response reaches kLevel, interpolated within a plant step.
class RiseTimer {
 public:
  // One step's response as a share of the step; true once it has reached kLevel.
  bool reached(double rise) {
    if (rise >= kLevel) {
      time_s_ =
          (static_cast<double>(steps_) + (kLevel - previous_) / (rise - previous_)) * kPlantStepS;
      return true;
    }
    previous_ = rise;
    ++steps_;
    return false;
  }
  double time_s() const { return time_s_; }

 private:
  double previous_ = 0.0;
  long steps_ = 0;
  double time_s_ = 0.0;
};

}  // namespace

double true_speed_lag_s(const plant_sim::DriveParameters& drive, double moving_mass_kg,
                        const SpeedPiGains& pi, double entry_speed_rpm, double tach_filter_s) {
  plant_sim::CarriageDrive d(drive);
  const double limit_a = drive.converter.current_limit_a;
  control::IncrementalPi<double> speed_pi(
      {pi.gain_a_per_rpm, pi.integral_time_s, kPlantStepS * kStepsPerTick, {-limit_a, limit_a}});
  plant_sim::DriveTerminals t;
  t.run_forward = true;
  const double decay = std::exp(-kPlantStepS / tach_filter_s);
  double tach_rpm = 0.0;
  double reference_rpm = entry_speed_rpm;
  const auto settle_steps = static_cast<long>(kSettleS / kPlantStepS);
  const auto total_steps = settle_steps + static_cast<long>(kMeasureS / kPlantStepS);
  double before_rpm = 0.0;
  RiseTimer timer;
  for (long k = 0; k < total_steps; ++k) {
    if (k == settle_steps) {
      before_rpm = d.state().speed_rpm;
      reference_rpm = entry_speed_rpm * (1.0 + kStepFraction);
    }
    if (k % kStepsPerTick == 0) {
      t.current_reference_a = speed_pi.step(reference_rpm - tach_rpm);
    }
    d.step(kPlantStepS, t, 0.0, moving_mass_kg);
    tach_rpm = d.state().speed_rpm + (tach_rpm - d.state().speed_rpm) * decay;
    if (k >= settle_steps) {
      const double rise = (d.state().speed_rpm - before_rpm) / (entry_speed_rpm * kStepFraction);
      if (timer.reached(rise)) {
        return timer.time_s();
      }
    }
  }
  return 0.0;
}

double true_entry_lag_s(const plant_sim::SawSpec& saw, double entry_cut_a) {
  plant_sim::SawSpec smooth = saw;
  smooth.ripple_fraction = 0.0;
  plant_sim::SawWheels wheels;
  wheels.weld_fraction = 0.0;
  plant_sim::SawLoad idle(smooth, wheels);
  if (!idle.induction() || !(entry_cut_a > 0.0)) {
    return 0.0;
  }
  const auto settle_steps = static_cast<long>(kSettleS / kPlantStepS);
  for (long k = 0; k < settle_steps; ++k) {
    idle.step(kPlantStepS, 0.0);
  }
  const double from_a = idle.active_current_a();
  const double to_a = idle.steady_active_a(entry_cut_a);
  RiseTimer timer;
  for (long k = 0; k < settle_steps; ++k) {
    idle.step(kPlantStepS, entry_cut_a);
    if (timer.reached((idle.active_current_a() - from_a) / (to_a - from_a))) {
      return timer.time_s();
    }
  }
  return 0.0;
}

}  // namespace bench

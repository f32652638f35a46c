#include "bench/causal_floor.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "plant_sim/saw_load.hpp"
#include "plant_sim/sawmill.hpp"

namespace bench {
namespace {

constexpr double kPlantStepS = plant_sim::kStepS;  // as in the bench's runs
constexpr int kStepsPerSample = 2;                 // the metrics' 1 ms
constexpr double kIdleS = 2.0;                     // the saw idles to its steady no-load first
constexpr double kLeadInM = 0.05;

}  // namespace

DriveAbility drive_ability(const plant_sim::DriveParameters& d, double moving_mass_kg,
                           double saw_load_a) {
  const double torque_nm = d.motor.torque_nm_per_a() * d.converter.current_limit_a;
  const double drag_nm =
      d.resisting_torque_nm(moving_mass_kg, d.carriage.feed_force_n_per_a * saw_load_a);
  // Shaft acceleration [rad/s^2] times the radius: the carriage's.
  const double per_nm = d.carriage.effective_radius_m() / d.shaft_inertia_kg_m2(moving_mass_kg);
  return {(torque_nm - drag_nm) * per_nm, (torque_nm + drag_nm) * per_nm,
          d.converter.current_loop_lag_s};
}

double SpeedCeiling::at(double x_m) const {
  const double i = std::floor(x_m / step_m);
  if (!(i >= 0.0) || i >= static_cast<double>(speed_m_s.size())) {
    return std::numeric_limits<double>::infinity();
  }
  return speed_m_s[static_cast<std::size_t>(i)];
}

Metrics causal_floor(const plant_sim::LogProfile& log, const plant_sim::SawSpec& saw,
                     const RunLimits& limits, const DriveAbility& drive, double detection_delay_s,
                     const SpeedCeiling* ceiling) {
  plant_sim::SawLoad load(saw);
  for (long k = 0; k < std::lround(kIdleS / kPlantStepS); ++k) {
    load.step(kPlantStepS, 0.0);
  }
  const double no_load_a = load.no_load_current_a();
  // Where the blade was one detection delay ago, a step at a time.
  const auto delay_steps = static_cast<std::size_t>(std::lround(detection_delay_s / kPlantStepS));
  double x = -kLeadInM;
  const double entry_m_s = limits.entry_speed_m_min / 60.0;
  double v = entry_m_s;
  // The torque, so the acceleration, follows its command through the current loop's lag:
  // v + lag dv/dt is the speed the carriage ends at if the command went to zero now.
  // Moving that at the drive's ability, straight for the target, is the fastest v can go.
  double ends_at = v;
  const double follow =
      drive.torque_lag_s > 0.0 ? -std::expm1(-kPlantStepS / drive.torque_lag_s) : 1.0;
  std::deque<double> seen(delay_steps + 1, x);
  std::vector<Sample> trace;
  const double length = log.wood_to_m();  // the board is through where the wood ends
  const auto budget = static_cast<long>(4.0 * (oracle_cut_time_s(log, limits) + 10.0) /
                                        kPlantStepS);  // a run that stalls
  for (long k = 0; k < budget && x <= length + 0.01; ++k) {
    // In the air before a plane's wood it comes down to the entry speed there in time,
    // as a controller that knows where the scanned wood starts does.
    const double to_wood_m = log.wood_from_m() - seen.front();
    const double reactive =
        to_wood_m > 0.0
            ? std::min(oracle_speed_m_s(log, limits, seen.front()),
                       std::sqrt(entry_m_s * entry_m_s + 2.0 * drive.braking_m_s2 * to_wood_m))
            : oracle_speed_m_s(log, limits, seen.front());
    const double target =
        ceiling != nullptr ? std::min(reactive, ceiling->at(x + v * drive.torque_lag_s)) : reactive;
    ends_at += std::clamp(target - ends_at, -drive.braking_m_s2 * kPlantStepS,
                          drive.acceleration_m_s2 * kPlantStepS);
    v += (ends_at - v) * follow;
    const double kj = log.kj_a_per_rpm(x);
    load.step(kPlantStepS, kj * v / kFeedPerRpmMS);
    x += v * kPlantStepS;
    seen.pop_front();
    seen.push_back(x);
    if (k % kStepsPerSample == 0) {
      trace.push_back({static_cast<double>(k) * kPlantStepS, x, load.stator_current_a() - no_load_a,
                       v, kj, kj});
    }
  }
  return compute_metrics(trace, log, limits);
}

}  // namespace bench

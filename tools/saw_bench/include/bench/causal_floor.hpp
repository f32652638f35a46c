// The causal floor (docs/bench.md): beside the oracle, which knows the whole log, the
// best that any controller without preview could do on this run's saw and carriage. Its
// feed
//   - knows the true K_j at the blade one detection delay late (one 5 ms sample);
//   - heads for the oracle's feed there, min(max feed, K1 limit / K_j), the entry speed on
//     the entry;
//   - gets there as fast as the carriage drive can, at its current limit with this run's
//     moving mass, friction and the cut's feed force counted, and with its torque behind
//     the command by the converter's current loop: no drive brakes the instant it is told;
// and the saw's current follows it through the saw's own lag, on a copy of the run's saw
// motor. The floor's run is judged by compute_metrics, as the firmware's is.
#pragma once

#include <vector>

#include "bench/metrics.hpp"
#include "plant_sim/drive.hpp"
#include "plant_sim/log_profile.hpp"
#include "plant_sim/scenario.hpp"

namespace bench {

struct DriveAbility {
  double acceleration_m_s2;
  double braking_m_s2;
  double torque_lag_s = 0.0;  // the armature current's first-order lag behind its reference
};

// The carriage's acceleration and braking at the converter's current limit: its torque
// on the motor shaft's inertia, the gearbox's and the moving mass's, against or with the
// rolling friction and the feed force of a cut at `saw_load_a`; and the current loop's lag.
DriveAbility drive_ability(const plant_sim::DriveParameters& drive, double moving_mass_kg,
                           double saw_load_a);

inline constexpr double kFloorDetectionDelayS = 0.005;
// From a mains cycle's pair to a 40 ms window and a cycle (the waveform path's knot watch,
// the transducer's through its response), and the true-RMS transducer's default t90
// (docs/plant.md).
inline constexpr double kLateFloorDelaysS[] = {0.015, 0.025, 0.035, 0.045, 0.065, 0.1};

// A plan the floor's feed may not exceed along the log, every `step_m` from its face
// (preview_floor.hpp); none before the face or past the plan's end.
struct SpeedCeiling {
  double step_m = 1e-3;
  std::vector<double> speed_m_s;
  double at(double x_m) const;
};

// The floor's run from 5 cm before the log's face to its end; with a ceiling, it is held
// under the ceiling where the carriage will be when its torque answers.
Metrics causal_floor(const plant_sim::LogProfile& log, const plant_sim::SawSpec& saw,
                     const RunLimits& limits, const DriveAbility& drive,
                     double detection_delay_s = kFloorDetectionDelayS,
                     const SpeedCeiling* ceiling = nullptr);

}  // namespace bench

// A bench scenario: one log through the saw, in the JSON format of
// tools/scenarios/README.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plant_sim {

struct Knot {
  double at_m;
  double length_m;
  double hardness;
};

struct HardnessPoint {
  double at_m;
  double factor;
};

struct LogSpec {
  double length_m;
  double entry_diameter_cm;
  double exit_diameter_cm;
  double hardness;
  std::vector<HardnessPoint> hardness_profile;  // optional; empty means 1 everywhere
  std::vector<Knot> knots;
};

struct SawSpec {
  double current_limit_a;                // I_A*: permitted load current above no-load
  double no_load_current_a;              // I0
  double load_coefficient_a_per_rpm_cm;  // kappa
  double load_time_constant_s;           // T_j
};

struct SensorSpec {
  double current_noise_a;  // standard deviation of white noise on the saw current
  std::uint64_t seed;      // seed of every random source in the run
};

struct Scenario {
  std::string name;
  std::string description;
  LogSpec log;
  SawSpec saw;
  SensorSpec sensors;
  // Optional: the fault names (docs/firmware.md) this scenario provokes on purpose. The
  // bench fails a run that latches any other stopping fault, or misses one of these.
  std::vector<std::string> expected_faults;
};

// Either a scenario or a message that names the offending key, e.g.
// "log.knots[0].at_m: must be within [0, 4] (log.length_m)".
struct ScenarioLoad {
  std::optional<Scenario> scenario;
  std::string error;
};

// The longest log the virtual carriage carries (its rails and travel limits).
inline constexpr double kMaxLogLengthM = 8.0;

ScenarioLoad parse_scenario(std::string_view json_text);
ScenarioLoad load_scenario_file(const std::string& path);

}  // namespace plant_sim

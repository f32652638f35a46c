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

// The whole log (tools/scenarios/README.md, "The whole log"): optional, and absent in a
// single-pass scenario, whose one cut runs through the pith over the full diameter.

// A point of the hardness across the stem: at `at_share` of the way from the pith to the
// bark (an ellipse's normalised radius), the wood is `factor` times as hard.
struct RadialPoint {
  double at_share;
  double factor;
};

// One branch of a whorl: a cylinder from the pith to the bark.
struct Branch {
  double azimuth_deg;  // around the stem, from the blade's side (+y) towards the top (+z)
  double rise_deg;     // out of the cross-section towards the exit face (+x), or back (-)
  double diameter_cm;
  double hardness;  // the knot's wood against clear wood's 1
};

struct Whorl {
  double at_m;  // where its branches leave the pith
  std::vector<Branch> branches;
};

// The carriage's setworks: the first cutting plane `first_offset_cm` from the pith on the
// blade's side, and each board's thickness and the kerf moving the next one closer.
struct Setworks {
  double first_offset_cm;
  std::vector<double> boards_cm;
  double kerf_cm;
};

struct LogSpec {
  double length_m;
  double entry_diameter_cm;  // across the setworks' travel (y); the stem is `ovality` as tall
  double exit_diameter_cm;
  double hardness;
  std::vector<HardnessPoint> hardness_profile;  // optional; empty means 1 everywhere
  std::vector<Knot> knots;                      // over the whole height of every cut
  double ovality = 1.0;                         // height (z) over width (y)
  std::vector<RadialPoint> radial_hardness;     // optional; empty means 1 everywhere
  std::vector<Whorl> whorls;
  std::optional<Setworks> setworks;  // absent: one cut through the pith

  // Only the single-pass law's keys: the cut through the pith, full height, knots across it.
  bool single_pass_law() const {
    return ovality == 1.0 && radial_hardness.empty() && whorls.empty() && !setworks;
  }
};

// How the saw's current comes about: the induction motor on its wheels (the default), or
// the in-model law T_j dI_A/dt + I_A = K_j n that the estimator assumes (for comparison).
enum class SawModel { induction, first_order };

// The blade's gullets (docs/plant.md, "The gullet limit"): each tooth carries the wood it
// cuts, its bite times the cut's height, in its gullet, and filled past `fill` of the
// gullet's area the sawdust spills into the kerf.
struct BladeSpec {
  double pitch_mm;
  double gullet_area_mm2;
  double speed_m_s;  // the band's, at the saw motor's rated speed
  double fill;       // the share of the gullet's area the bite may fill

  // The share of the gullet a feed fills in a cut this tall.
  double fill_of(double feed_m_s, double height_cm) const {
    const double bite_mm = feed_m_s / speed_m_s * pitch_mm;
    return bite_mm * height_cm * 10.0 / gullet_area_mm2;
  }
  // The fastest feed that fills no more than `fill` [m/s].
  double feed_limit_m_s(double height_cm) const {
    return fill * gullet_area_mm2 / (height_cm * 10.0) / pitch_mm * speed_m_s;
  }
};

struct SawSpec {
  double current_limit_a;                // I_A*: permitted stator current above no-load
  double no_load_current_a;              // I0, the idling stator current
  double load_coefficient_a_per_rpm_cm;  // kappa
  double load_time_constant_s;           // T_j: the lag the wheels' inertia gives at the rating
  SawModel model = SawModel::induction;
  // Optional (docs/plant.md): the motor's nameplate beyond I0, and the wheels' ripple.
  double rated_current_a = 35.9;
  double rated_output_w = 30000.0;
  double rated_speed_rpm = 1470.0;
  double line_voltage_v = 660.0;
  double ripple_fraction = 0.02;  // wheel eccentricity: load torque ripple once per wheel turn
  // Watts of cutting power per scenario ampere of K_j n; 0: from this motor's own rating.
  // A population of machines keeps the nominal motor's, so that a log cuts the same.
  double cutting_w_per_a = 0.0;
  // Optional: without it the gullets are taken as never full.
  std::optional<BladeSpec> blade = std::nullopt;
};

// Optional: the carriage, where it differs from the plant's (docs/plant.md); what is not
// given is the plant configuration's.
struct MachineSpec {
  std::optional<double> carriage_mass_kg;
  std::optional<double> rolling_resistance;
};

// The saw current's transducer: a true-RMS converter (mean square through a first-order
// filter, then the root), or the ideal instantaneous RMS.
enum class CurrentTransducer { true_rms, ideal };

struct SensorSpec {
  double current_noise_a;  // standard deviation of white noise on the saw current
  std::uint64_t seed;      // seed of every random source in the run
  // Optional (docs/plant.md).
  CurrentTransducer current_transducer = CurrentTransducer::true_rms;
  double current_t90_s = 0.1;       // step response to 90 %
  double current_gain_error = 0.0;  // fraction of reading
  double current_offset_a = 0.0;
  double tach_gain_error = 0.0;  // fraction of reading
  double tach_noise_rpm = 0.0;   // white, at the ADC
  // The log scanner's stated accuracy per diameter or width, at two standard deviations
  // (log_scan.hpp); 0: it reads the stem exactly.
  double scan_accuracy_cm = 0.0;
};

struct Scenario {
  std::string name;
  std::string description;
  LogSpec log;
  SawSpec saw;
  SensorSpec sensors;
  MachineSpec machine;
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

#include "plant_sim/scenario.hpp"

#include "plant_sim/saw_load.hpp"
#include "scenario_json.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace plant_sim {
namespace {

using nlohmann::json;
using namespace scenario_json;

std::vector<std::string> expected_faults(const json& root) {
  std::vector<std::string> names;
  if (!root.contains("expected_faults")) {
    return names;
  }
  const json& list = root.at("expected_faults");
  if (!list.is_array()) {
    fail("expected_faults", "must be a list of fault names");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string() || list[i].get<std::string>().empty()) {
      fail("expected_faults[" + std::to_string(i) + "]", "must be a fault name");
    }
    names.push_back(list[i].get<std::string>());
  }
  return names;
}

// An optional word out of a list; its index, or fallback when absent.
int optional_choice(const json& parent, const std::string& path, const char* key, int fallback,
                    std::initializer_list<const char*> words) {
  if (!parent.contains(key)) {
    return fallback;
  }
  const json& v = parent.at(key);
  std::string allowed;
  int i = 0;
  for (const char* w : words) {
    if (v.is_string() && v.get<std::string>() == w) {
      return i;
    }
    allowed += (i++ == 0 ? "" : ", ") + std::string("\"") + w + "\"";
  }
  fail(path + "." + key, "must be one of " + allowed);
}

// The saw's optional keys. The nameplate must leave room for a load above no-load.
void saw_motor(const json& saw, SawSpec& s) {
  s.model =
      static_cast<SawModel>(optional_choice(saw, "saw", "model", 0, {"induction", "first-order"}));
  s.rated_current_a = optional_number(saw, "saw", "rated_current_a", s.rated_current_a, 1.0, 500.0);
  if (s.model == SawModel::induction && !(s.rated_current_a > 1.2 * s.no_load_current_a)) {
    fail("saw.rated_current_a", "must exceed 1.2 x saw.no_load_current_a for an induction motor");
  }
  s.rated_output_w = optional_number(saw, "saw", "rated_output_w", s.rated_output_w, 1000.0, 2e5);
  s.rated_speed_rpm =
      optional_number(saw, "saw", "rated_speed_rpm", s.rated_speed_rpm, 1300.0, 1495.0);
  s.line_voltage_v = optional_number(saw, "saw", "line_voltage_v", s.line_voltage_v, 100.0, 1000.0);
  s.ripple_fraction = optional_number(saw, "saw", "ripple_fraction", s.ripple_fraction, 0.0, 0.2);
  s.cutting_w_per_a = optional_number(saw, "saw", "cutting_w_per_a", 0.0, 0.0, 1e4);
  if (s.model == SawModel::induction) {
    SawMotorCircuit c{};
    if (!fit_saw_motor(rating_of(s), c)) {
      fail("saw",
           "no induction motor's circuit meets this nameplate (rated_current_a, "
           "rated_output_w, rated_speed_rpm, line_voltage_v, no_load_current_a)");
    }
  }
}

// The optional blade: all four keys, each within what band mills run.
std::optional<BladeSpec> blade(const json& saw) {
  if (!saw.contains("blade")) {
    return std::nullopt;
  }
  const json& b = object_at(saw, "saw", "blade");
  reject_unknown_keys(b, "saw.blade", {"pitch_mm", "gullet_area_mm2", "speed_m_s", "fill"});
  BladeSpec s{};
  s.pitch_mm = number_at(b, "saw.blade", "pitch_mm", 10.0, 120.0);
  s.gullet_area_mm2 = number_at(b, "saw.blade", "gullet_area_mm2", 20.0, 3000.0);
  s.speed_m_s = number_at(b, "saw.blade", "speed_m_s", 5.0, 80.0);
  s.fill = number_at(b, "saw.blade", "fill", 0.05, 0.9);
  return s;
}

void sensor_errors(const json& j, SensorSpec& s) {
  s.current_transducer = static_cast<CurrentTransducer>(
      optional_choice(j, "sensors", "current_transducer", 0, {"true-rms", "ideal"}));
  s.current_t90_s = optional_number(j, "sensors", "current_t90_s", s.current_t90_s, 0.0, 2.0, true);
  s.current_gain_error = optional_number(j, "sensors", "current_gain_error", 0.0, -0.2, 0.2);
  s.current_offset_a = optional_number(j, "sensors", "current_offset_a", 0.0, -5.0, 5.0);
  s.tach_gain_error = optional_number(j, "sensors", "tach_gain_error", 0.0, -0.2, 0.2);
  s.tach_noise_rpm = optional_number(j, "sensors", "tach_noise_rpm", 0.0, 0.0, 50.0);
  s.scan_accuracy_cm = optional_number(j, "sensors", "scan_accuracy_cm", 0.0, 0.0, 3.0);
}

// The saw: its four required keys, the motor's optional ones and the blade.
SawSpec saw_spec(const json& saw) {
  SawSpec s;
  reject_unknown_keys(
      saw, "saw",
      {"current_limit_a", "no_load_current_a", "load_coefficient_a_per_rpm_cm",
       "load_time_constant_s", "model", "rated_current_a", "rated_output_w", "rated_speed_rpm",
       "line_voltage_v", "ripple_fraction", "cutting_w_per_a", "blade"});
  s.current_limit_a = number_at(saw, "saw", "current_limit_a", 0.0, 100.0, true);
  s.no_load_current_a = number_at(saw, "saw", "no_load_current_a", 0.0, 100.0);
  s.load_coefficient_a_per_rpm_cm =
      number_at(saw, "saw", "load_coefficient_a_per_rpm_cm", 0.0, 1.0, true);
  s.load_time_constant_s = number_at(saw, "saw", "load_time_constant_s", 0.001, 10.0);
  saw_motor(saw, s);
  s.blade = blade(saw);
  return s;
}

Scenario parse(const json& root) {
  if (!root.is_object()) {
    fail("(top level)", "must be an object");
  }
  reject_unknown_keys(
      root, "", {"name", "description", "log", "saw", "sensors", "machine", "expected_faults"});
  Scenario s;
  s.name = text_at(root, "name", true);
  s.description = text_at(root, "description", false);

  const json& log = object_at(root, "", "log");
  reject_unknown_keys(
      log, "log",
      {"length_m", "entry_diameter_cm", "exit_diameter_cm", "hardness", "hardness_profile", "knots",
       "ovality", "radial_hardness", "whorls", "setworks"});
  s.log.length_m = number_at(log, "log", "length_m", 0.0, kMaxLogLengthM, true);
  s.log.entry_diameter_cm = number_at(log, "log", "entry_diameter_cm", 5.0, 120.0);
  s.log.exit_diameter_cm = number_at(log, "log", "exit_diameter_cm", 5.0, 120.0);
  s.log.hardness = number_at(log, "log", "hardness", 0.0, kMaxFactor, true);
  s.log.hardness_profile = hardness_profile(log, s.log.length_m);
  s.log.knots = knots(log, s.log.length_m);
  whole_log(log, s.log);

  s.saw = saw_spec(object_at(root, "", "saw"));

  const json& sensors = object_at(root, "", "sensors");
  reject_unknown_keys(
      sensors, "sensors",
      {"current_noise_a", "seed", "current_transducer", "current_t90_s", "current_gain_error",
       "current_offset_a", "tach_gain_error", "tach_noise_rpm", "scan_accuracy_cm"});
  sensor_errors(sensors, s.sensors);
  if (root.contains("machine")) {
    const json& machine = object_at(root, "", "machine");
    reject_unknown_keys(machine, "machine", {"carriage_mass_kg", "rolling_resistance"});
    if (machine.contains("carriage_mass_kg")) {
      s.machine.carriage_mass_kg = number_at(machine, "machine", "carriage_mass_kg", 300.0, 5000.0);
    }
    if (machine.contains("rolling_resistance")) {
      s.machine.rolling_resistance =
          number_at(machine, "machine", "rolling_resistance", 0.001, 0.05);
    }
  }
  s.sensors.current_noise_a = number_at(sensors, "sensors", "current_noise_a", 0.0, 10.0);
  const json& seed = member(sensors, "sensors", "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
    fail("sensors.seed", "must be a non-negative integer");
  }
  s.sensors.seed = seed.get<std::uint64_t>();
  s.expected_faults = expected_faults(root);
  return s;
}

}  // namespace

ScenarioLoad parse_scenario(std::string_view json_text) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (4e999), which is
    // valid JSON.
    return {std::nullopt, std::string("not valid JSON: ") + e.what()};
  }
  try {
    return {parse(root), {}};
  } catch (const ScenarioError& e) {
    return {std::nullopt, e.what()};
  }
}

ScenarioLoad load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return {std::nullopt, path + ": cannot be opened"};
  }
  std::ostringstream text;
  text << in.rdbuf();
  ScenarioLoad load = parse_scenario(text.str());
  if (!load.scenario) {
    load.error = path + ": " + load.error;
  }
  return load;
}

}  // namespace plant_sim

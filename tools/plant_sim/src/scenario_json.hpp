// The scenario loader's field readers (scenario.cpp, scenario_log.cpp): each names the
// offending key in the error it throws, which the loader's boundary turns into
// ScenarioLoad::error.
#pragma once

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant_sim/scenario.hpp"

namespace plant_sim::scenario_json {

using json = nlohmann::json;

// Thrown inside the loader only, and turned into ScenarioLoad::error at its boundary.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const std::string& key, const std::string& what) {
  throw ScenarioError(key + ": " + what);
}

inline std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

inline void reject_unknown_keys(const json& object, const std::string& path,
                                std::initializer_list<const char*> known) {
  for (const auto& item : object.items()) {
    bool found = false;
    for (const char* k : known) {
      found = found || item.key() == k;
    }
    if (!found) {
      fail(path.empty() ? item.key() : path + "." + item.key(), "unknown key");
    }
  }
}

inline const json& member(const json& object, const std::string& path, const char* key) {
  const std::string name = path.empty() ? key : path + "." + key;
  if (!object.contains(key)) {
    fail(name, "missing");
  }
  return object.at(key);
}

inline const json& object_at(const json& parent, const std::string& path, const char* key) {
  const json& value = member(parent, path, key);
  if (!value.is_object()) {
    fail(path.empty() ? key : path + "." + key, "must be an object");
  }
  return value;
}

// A finite number in [low, high] (or (low, high] when low_open).
inline double number(const json& value, const std::string& key, double low, double high,
                     bool low_open = false) {
  if (!value.is_number()) {
    fail(key, "must be a number");
  }
  const double v = value.get<double>();
  const bool below = low_open ? !(v > low) : !(v >= low);
  if (!std::isfinite(v) || below || v > high) {
    fail(key, "must be in " + std::string(low_open ? "(" : "[") + format_number(low) + ", " +
                  format_number(high) + "], got " + format_number(v));
  }
  return v;
}

inline double number_at(const json& parent, const std::string& path, const char* key, double low,
                        double high, bool low_open = false) {
  return number(member(parent, path, key), path + "." + key, low, high, low_open);
}

inline std::string text_at(const json& parent, const char* key, bool required) {
  if (!parent.contains(key)) {
    if (required) {
      fail(key, "missing");
    }
    return {};
  }
  const json& value = parent.at(key);
  if (!value.is_string() || (required && value.get<std::string>().empty())) {
    fail(key, required ? "must be a non-empty string" : "must be a string");
  }
  return value.get<std::string>();
}

// An optional number: the default when absent.
inline double optional_number(const json& parent, const std::string& path, const char* key,
                              double fallback, double low, double high, bool low_open = false) {
  return parent.contains(key) ? number_at(parent, path, key, low, high, low_open) : fallback;
}

inline constexpr double kMaxFactor = 10.0;

// The log's axial keys (hardness_profile, knots) and the whole log's (scenario_log.cpp).
std::vector<HardnessPoint> hardness_profile(const json& log, double length_m);
std::vector<Knot> knots(const json& log, double length_m);
void whole_log(const json& log, LogSpec& spec);

}  // namespace plant_sim::scenario_json

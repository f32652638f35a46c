// The scenario's log: its axial hardness (profile, knots) and the whole log's keys, the
// stem's shape, the hardness across it, its whorls and the setworks (stem.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plant_sim/stem.hpp"
#include "scenario_json.hpp"

namespace plant_sim::scenario_json {
namespace {

// An optional non-empty list of [at, factor] pairs under `name`, `at` strictly rising
// within [0, at_high].
struct FactorPoint {
  double at;
  double factor;
};
std::vector<FactorPoint> factor_points(const json& log, const char* name, const char* at_name,
                                       double at_high) {
  std::vector<FactorPoint> points;
  if (!log.contains(name)) {
    return points;
  }
  const std::string list_key = std::string("log.") + name;
  const json& list = log.at(name);
  if (!list.is_array() || list.empty()) {
    fail(list_key, std::string("must be a non-empty list of [") + at_name + ", factor] points");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = list_key + "[" + std::to_string(i) + "]";
    const json& point = list.at(i);
    if (!point.is_array() || point.size() != 2) {
      fail(key, std::string("must be a pair [") + at_name + ", factor]");
    }
    const double at = number(point.at(0), key + "." + at_name, 0.0, at_high);
    const double factor = number(point.at(1), key + ".factor", 0.0, kMaxFactor, true);
    if (!points.empty() && !(at > points.back().at)) {
      fail(key + "." + at_name, "must be greater than the previous point's");
    }
    points.push_back({at, factor});
  }
  return points;
}

Branch branch(const json& b, const std::string& key) {
  if (!b.is_object()) {
    fail(key, "must be an object");
  }
  reject_unknown_keys(b, key, {"azimuth_deg", "rise_deg", "diameter_cm", "hardness"});
  Branch out{};
  out.azimuth_deg = number_at(b, key, "azimuth_deg", 0.0, 360.0);
  out.rise_deg = number_at(b, key, "rise_deg", -80.0, 80.0);
  out.diameter_cm = number_at(b, key, "diameter_cm", 0.0, 20.0, true);
  out.hardness = number_at(b, key, "hardness", 0.0, kMaxFactor, true);
  return out;
}

std::vector<Whorl> whorls(const json& log, double length_m) {
  std::vector<Whorl> out;
  if (!log.contains("whorls")) {
    return out;
  }
  const json& list = log.at("whorls");
  if (!list.is_array()) {
    fail("log.whorls", "must be a list");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "log.whorls[" + std::to_string(i) + "]";
    const json& w = list.at(i);
    if (!w.is_object()) {
      fail(key, "must be an object");
    }
    reject_unknown_keys(w, key, {"at_m", "branches"});
    Whorl whorl{};
    whorl.at_m = number_at(w, key, "at_m", 0.0, length_m);
    const json& branches = member(w, key, "branches");
    if (!branches.is_array() || branches.empty()) {
      fail(key + ".branches", "must be a non-empty list");
    }
    for (std::size_t j = 0; j < branches.size(); ++j) {
      whorl.branches.push_back(
          branch(branches.at(j), key + ".branches[" + std::to_string(j) + "]"));
    }
    out.push_back(whorl);
  }
  return out;
}

// Every pass's plane must cut the stem at one end at least. It may enter the stem partway
// along, where the log is wider than at its entry end (a tapered log's opening cuts), or
// leave it, where the log narrows towards its exit end; a setworks that runs past both
// would cut nothing.
Setworks setworks(const json& log, const LogSpec& spec) {
  const json& j = log.at("setworks");
  if (!j.is_object()) {
    fail("log.setworks", "must be an object");
  }
  reject_unknown_keys(j, "log.setworks", {"first_offset_cm", "boards_cm", "kerf_cm"});
  Setworks s{};
  const double wider_cm = 0.5 * std::max(spec.entry_diameter_cm, spec.exit_diameter_cm);
  const auto within = [&](double offset_cm, const std::string& key) {
    if (!(std::abs(offset_cm) < wider_cm)) {
      fail(key, "puts its pass's plane " + format_number(offset_cm) +
                    " cm from the pith, outside the log's wider end (half-width " +
                    format_number(wider_cm) + " cm)");
    }
  };
  s.first_offset_cm = number_at(j, "log.setworks", "first_offset_cm", -wider_cm, wider_cm);
  within(s.first_offset_cm, "log.setworks.first_offset_cm");
  s.kerf_cm = number_at(j, "log.setworks", "kerf_cm", 0.0, 2.0);
  const json& boards = member(j, "log.setworks", "boards_cm");
  if (!boards.is_array()) {
    fail("log.setworks.boards_cm", "must be a list of thicknesses");
  }
  double offset_cm = s.first_offset_cm;
  for (std::size_t i = 0; i < boards.size(); ++i) {
    const std::string key = "log.setworks.boards_cm[" + std::to_string(i) + "]";
    s.boards_cm.push_back(number(boards.at(i), key, 0.0, 30.0, true));
    offset_cm -= s.boards_cm.back() + s.kerf_cm;
    within(offset_cm, key);
  }
  return s;
}

}  // namespace

std::vector<HardnessPoint> hardness_profile(const json& log, double length_m) {
  std::vector<HardnessPoint> out;
  for (const FactorPoint& p : factor_points(log, "hardness_profile", "at_m", length_m)) {
    out.push_back({p.at, p.factor});
  }
  return out;
}

std::vector<Knot> knots(const json& log, double length_m) {
  std::vector<Knot> out;
  if (!log.contains("knots")) {
    return out;
  }
  const json& list = log.at("knots");
  if (!list.is_array()) {
    fail("log.knots", "must be a list");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "log.knots[" + std::to_string(i) + "]";
    const json& knot = list.at(i);
    if (!knot.is_object()) {
      fail(key, "must be an object");
    }
    reject_unknown_keys(knot, key, {"at_m", "length_m", "hardness"});
    Knot k{};
    k.at_m = number_at(knot, key, "at_m", 0.0, length_m);
    k.length_m = number_at(knot, key, "length_m", 0.0, length_m - k.at_m, true);
    k.hardness = number_at(knot, key, "hardness", 0.0, kMaxFactor, true);
    out.push_back(k);
  }
  return out;
}

void whole_log(const json& log, LogSpec& spec) {
  spec.ovality = optional_number(log, "log", "ovality", 1.0, 0.5, 2.0);
  for (const FactorPoint& p : factor_points(log, "radial_hardness", "at_share", 1.0)) {
    spec.radial_hardness.push_back({p.at, p.factor});
  }
  spec.whorls = whorls(log, spec.length_m);
  if (log.contains("setworks")) {
    spec.setworks = setworks(log, spec);
  }
}

}  // namespace plant_sim::scenario_json

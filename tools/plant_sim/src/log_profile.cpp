#include "plant_sim/log_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant_sim/held_linear.hpp"
#include "plant_sim/stem.hpp"

namespace plant_sim {
namespace {

constexpr double kTableStepM = 1e-3;

// Where the plane y = s has a chord: from the first x to the last, by bisection from the
// end that has one (the scenario's setworks puts every plane inside one end of the stem).
// A stem's radius is monotone along it, so the wood is one stretch.
struct WoodSpan {
  double from_m;
  double to_m;
};

WoodSpan plane_wood_m(const LogSpec& log, double offset_cm) {
  const auto cuts = [&](double x) { return half_chord_cm(section_at(log, x), offset_cm) > 0.0; };
  const auto edge = [&](double wood, double air) {
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (air + wood);
      (cuts(mid) ? wood : air) = mid;
    }
    return wood;
  };
  const bool at_entry = cuts(0.0);
  const bool at_exit = cuts(log.length_m);
  return {at_entry ? 0.0 : edge(log.length_m, 0.0),
          at_exit ? log.length_m : edge(0.0, log.length_m)};
}

}  // namespace

LogProfile::LogProfile(const LogSpec& log, double load_coefficient_a_per_rpm_cm, std::size_t pass)
    : log_(log),
      kappa_(load_coefficient_a_per_rpm_cm),
      pass_(std::min(pass, passes(log) - 1)),
      wood_to_m_(log.length_m) {
  if (!log_.single_pass_law()) {
    tabulate();
  }
}

std::size_t LogProfile::passes(const LogSpec& log) {
  return pass_offsets_cm(log).size();
}

// The cut's effective height, and the wood's alone, every millimetre; the axial factors
// (profile, knots) multiply them exactly where asked.
void LogProfile::tabulate() {
  const std::vector<double> offsets = pass_offsets_cm(log_);
  offset_cm_ = offsets[pass_];
  previous_offset_cm_ = pass_ > 0 ? offsets[pass_ - 1] : 1e9;
  const auto steps = static_cast<std::size_t>(std::ceil(log_.length_m / kTableStepM));
  step_m_ = log_.length_m / static_cast<double>(steps);
  const std::vector<BranchCrossing> crossings = branch_crossings(log_, offset_cm_);
  for (const BranchCrossing& k : crossings) {
    crossing_edges_m_.push_back(k.at_m - k.half_length_m);
    crossing_edges_m_.push_back(k.at_m + k.half_length_m);
  }
  const WoodSpan wood = plane_wood_m(log_, offset_cm_);
  wood_from_m_ = wood.from_m;
  wood_to_m_ = wood.to_m;
  kj_.resize(steps + 1);
  wood_kj_.resize(steps + 1);
  for (std::size_t i = 0; i <= steps; ++i) {
    const double x = static_cast<double>(i) * step_m_;
    const Section c = section_at(log_, x);
    const double wood_cm = hardness_height_cm(log_, c, offset_cm_);
    const double half = half_chord_cm(c, offset_cm_);
    double knots_cm = 0.0;
    for (const BranchCrossing& k : crossings) {
      if (std::abs(x - k.at_m) <= k.half_length_m) {
        knots_cm += k.extra_hardness * crossing_height_cm(k, x, half);
      }
    }
    wood_kj_[i] = wood_cm;
    kj_[i] = std::max(0.0, wood_cm + knots_cm);
  }
}

double LogProfile::table_at(const std::vector<double>& table, double x_m) const {
  const double at = std::clamp(x_m, 0.0, log_.length_m) / step_m_;
  const auto i = std::min(static_cast<std::size_t>(at), table.size() - 2);
  const double t = at - static_cast<double>(i);
  return table[i] + t * (table[i + 1] - table[i]);
}

double LogProfile::cut_height_cm(double x_m) const {
  return step_m_ > 0.0 ? 2.0 * half_chord_cm(section_at(log_, x_m), offset_cm_) : diameter_cm(x_m);
}

double LogProfile::diameter_cm(double x_m) const {
  const double x = std::clamp(x_m, 0.0, log_.length_m);
  return log_.entry_diameter_cm +
         (log_.exit_diameter_cm - log_.entry_diameter_cm) * x / log_.length_m;
}

double LogProfile::profile_factor(double x_m) const {
  return held_linear(log_.hardness_profile, &HardnessPoint::at_m, x_m);
}

double LogProfile::knot_factor(double x_m) const {
  double factor = 1.0;
  for (const Knot& k : log_.knots) {
    if (x_m >= k.at_m && x_m < k.at_m + k.length_m) {
      factor *= k.hardness;
    }
  }
  return factor;
}

double LogProfile::hardness(double x_m) const {
  return log_.hardness * profile_factor(x_m) * knot_factor(x_m);
}

double LogProfile::kj_a_per_rpm(double x_m) const {
  if (!in_wood(x_m)) {
    return 0.0;
  }
  const double height_cm = step_m_ > 0.0 ? table_at(kj_, x_m) : diameter_cm(x_m);
  return kappa_ * hardness(x_m) * height_cm;
}

double LogProfile::knot_excess(double x_m) const {
  if (!in_wood(x_m)) {
    return 0.0;
  }
  double branches = 1.0;
  if (step_m_ > 0.0) {
    const double wood = table_at(wood_kj_, x_m);
    branches = wood > 0.0 ? table_at(kj_, x_m) / wood : 1.0;
  }
  return std::max(0.0, branches * knot_factor(x_m) - 1.0);
}

double LogProfile::max_kj_a_per_rpm(bool with_knots) const {
  const auto kj = [&](double x) {
    const double h = log_.hardness * profile_factor(x) * (with_knots ? knot_factor(x) : 1.0);
    const double height_cm =
        step_m_ > 0.0 ? table_at(with_knots ? kj_ : wood_kj_, x) : diameter_cm(x);
    return kappa_ * h * height_cm;
  };
  double best = std::max(kj(0.0), kj(log_.length_m));
  const int steps = static_cast<int>(std::ceil(log_.length_m / 1e-3));
  for (int i = 0; i <= steps; ++i) {
    best = std::max(best, kj(std::min(log_.length_m, i * 1e-3)));
  }
  for (const Knot& k : log_.knots) {
    best = std::max(best, kj(k.at_m));
  }
  for (const HardnessPoint& p : log_.hardness_profile) {
    best = std::max(best, kj(p.at_m));
  }
  return best;
}

std::vector<double> LogProfile::breakpoints_m() const {
  std::vector<double> x = {0.0, log_.length_m};
  const auto add = [&](double at) {
    if (at > 0.0 && at < log_.length_m) {
      x.push_back(at);
    }
  };
  for (const Knot& k : log_.knots) {
    add(k.at_m);
    add(k.at_m + k.length_m);
  }
  for (const HardnessPoint& p : log_.hardness_profile) {
    add(p.at_m);
  }
  for (const double edge : crossing_edges_m_) {
    add(edge);
  }
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

double LogProfile::volume_m3() const {
  if (step_m_ > 0.0) {
    // What the passes before have left: the section on the carriage's side of their plane.
    double cm2_m = 0.0;
    const auto steps = kj_.size() - 1;
    for (std::size_t i = 0; i < steps; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * step_m_;
      cm2_m += area_below_cm2(section_at(log_, x), previous_offset_cm_) * step_m_;
    }
    return cm2_m * 1e-4;
  }
  const double r1 = log_.entry_diameter_cm / 200.0;
  const double r2 = log_.exit_diameter_cm / 200.0;
  return std::numbers::pi * log_.length_m * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
}

}  // namespace plant_sim

#include "plant_sim/log_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plant_sim {

LogProfile::LogProfile(const LogSpec& log, double load_coefficient_a_per_rpm_cm)
    : log_(log), kappa_(load_coefficient_a_per_rpm_cm) {}

double LogProfile::diameter_cm(double x_m) const {
  const double x = std::clamp(x_m, 0.0, log_.length_m);
  return log_.entry_diameter_cm +
         (log_.exit_diameter_cm - log_.entry_diameter_cm) * x / log_.length_m;
}

// Linear between points, held constant beyond the ends.
double LogProfile::profile_factor(double x_m) const {
  const auto& p = log_.hardness_profile;
  if (p.empty()) {
    return 1.0;
  }
  if (x_m <= p.front().at_m) {
    return p.front().factor;
  }
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (x_m <= p[i].at_m) {
      const double t = (x_m - p[i - 1].at_m) / (p[i].at_m - p[i - 1].at_m);
      return p[i - 1].factor + t * (p[i].factor - p[i - 1].factor);
    }
  }
  return p.back().factor;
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
  return kappa_ * hardness(x_m) * diameter_cm(x_m);
}

double LogProfile::max_kj_a_per_rpm(bool with_knots) const {
  const auto kj = [&](double x) {
    const double h = log_.hardness * profile_factor(x) * (with_knots ? knot_factor(x) : 1.0);
    return kappa_ * h * diameter_cm(x);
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
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

double LogProfile::volume_m3() const {
  const double r1 = log_.entry_diameter_cm / 200.0;
  const double r2 = log_.exit_diameter_cm / 200.0;
  return std::numbers::pi * log_.length_m * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
}

}  // namespace plant_sim

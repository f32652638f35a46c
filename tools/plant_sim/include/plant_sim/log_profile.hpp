// The load law of tools/scenarios/README.md along one log:
//   D(x) = entry + (exit - entry) x / L,  H(x) = hardness * profile(x) * knot factors,
//   K_j(x) = kappa H(x) D(x)  [A/rpm],  and K_j = 0 outside [0, L].
#pragma once

#include <vector>

#include "plant_sim/scenario.hpp"

namespace plant_sim {

class LogProfile {
 public:
  LogProfile(const LogSpec& log, double load_coefficient_a_per_rpm_cm);

  double length_m() const { return log_.length_m; }
  double diameter_cm(double x_m) const;
  double hardness(double x_m) const;
  // Zero outside [0, L]: the blade is not in the wood.
  double kj_a_per_rpm(double x_m) const;
  bool in_wood(double x_m) const { return x_m >= 0.0 && x_m <= log_.length_m; }

  // Every x in [0, L] where K_j is not smooth, sorted, 0 and L included: the knot edges
  // and the hardness profile's points. Between two of them K_j is a quadratic in x.
  std::vector<double> breakpoints_m() const;
  // Largest K_j over the log (knots included or not), on a 1 mm grid plus every knot edge.
  double max_kj_a_per_rpm(bool with_knots) const;
  // Volume of the frustum, for the carriage's moving mass.
  double volume_m3() const;

 private:
  double profile_factor(double x_m) const;
  double knot_factor(double x_m) const;

  LogSpec log_;
  double kappa_;
};

}  // namespace plant_sim

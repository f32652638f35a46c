// An independent evaluation of the paper's criterion (eq. 15 and 17) in physical
// units, and a double-precision reference optimiser over it. Nothing here shares code
// with the tuner: it filters polynomials with Eigen vectors and searches with a
// multi-start Nelder-Mead.
#pragma once

#include <array>

#include "control/pid_coefficients.hpp"
#include "control/tuning_model.hpp"

namespace saw::test {

struct CriterionSetup {
  double kj_a_per_rpm = 0.0359;
  double speed_loop_gain = 1.0;    // K_N
  double control_weight = 0.5;     // r, per-unit
  double current_base_a = 35.9;    // 1 pu of current
  double speed_base_rpm = 1500.0;  // 1 pu of speed reference
  int horizon = 40;                // N
};

using Coefficients = std::array<double, 3>;  // p0, p1, p2 in rpm/A

template <typename Scalar>
Coefficients as_coefficients(const control::PidCoefficients<Scalar>& c) {
  return {static_cast<double>(c.p0), static_cast<double>(c.p1), static_cast<double>(c.p2)};
}

// J for a reference step of 1 pu, with e and du per-unit. Returns 1e30 for a loop that
// diverges within the horizon, without overflowing.
double paper_cost(const control::TuningModel<double>& m, const Coefficients& p,
                  const CriterionSetup& s);

// Largest closed-loop pole modulus of A (1 - q^-1) + q^-1 K_N K_j B P, from Eigen's
// eigenvalues of the companion matrix.
double largest_pole_modulus(const control::TuningModel<double>& m, const Coefficients& p,
                            const CriterionSetup& s);

struct ReferenceOptimum {
  Coefficients p;
  double cost;
};

// Multi-start Nelder-Mead on paper_cost; `starts` random starts plus one at the
// origin-scaled integrator, each run to a tight simplex.
ReferenceOptimum reference_optimum(const control::TuningModel<double>& m, const CriterionSetup& s,
                                   int starts = 24);

}  // namespace saw::test

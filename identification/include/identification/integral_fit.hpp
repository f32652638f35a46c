// Two-parameter least squares on the integral form of a first-order law, for the
// machine's lags and the carriage's acceleration, taken once per move.
//
// A first-order law T dy/dt + y = K u, integrated from t0, is linear in (K, T):
//   integral(y) = K integral(u) - T (y(t) - y(t0)).
// A law of acceleration dn/dt = K_m i - c, integrated, is too:
//   n(t) - n(t0) = K_m integral(i) - c (t - t0).
// Both are rows z = theta1 r1 + theta2 r2. Integrals rather than differences keep the
// measurement noise out of the regressors' derivative: a noisy sample enters once, not
// as the difference of two. The fit keeps the 2x2 normal equations only (five sums), so
// it costs the same for a move of any length.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

enum class FitStatus : std::uint8_t {
  ok,
  too_few_rows,     // fewer rows than the caller's minimum
  ill_conditioned,  // the two regressors did not vary independently (no excitation)
  non_finite,       // a row or the solution was not a finite number
  out_of_range,     // solved, but outside what the caller knows to be physical
};

template <Real Scalar>
struct FitResult {
  Scalar theta1;
  Scalar theta2;
  FitStatus status;
};

template <Real Scalar>
class IntegralFit {
 public:
  void reset() { *this = IntegralFit{}; }

  // One row. A non-finite row poisons the fit until reset(): a move with a corrupted
  // sample is not fitted at all, rather than fitted on part of its data.
  void add(Scalar z, Scalar r1, Scalar r2) {
    if (!control::is_finite(z) || !control::is_finite(r1) || !control::is_finite(r2)) {
      poisoned_ = true;
      return;
    }
    s11_ += r1 * r1;
    s12_ += r1 * r2;
    s22_ += r2 * r2;
    s1z_ += r1 * z;
    s2z_ += r2 * z;
    ++rows_;
  }

  // The solution. Ill-conditioned when the determinant is below `min_decorrelation`
  // times the product of the diagonal: 1 - (correlation of r1 and r2)^2, so 1e-3 asks
  // for a correlation under 0.9995.
  FitResult<Scalar> solve(std::uint32_t min_rows, Scalar min_decorrelation) const {
    if (poisoned_) {
      return {Scalar{0}, Scalar{0}, FitStatus::non_finite};
    }
    if (rows_ < min_rows || rows_ < 2U) {
      return {Scalar{0}, Scalar{0}, FitStatus::too_few_rows};
    }
    const Scalar det = s11_ * s22_ - s12_ * s12_;
    if (!(det > min_decorrelation * s11_ * s22_)) {
      return {Scalar{0}, Scalar{0}, FitStatus::ill_conditioned};
    }
    const Scalar theta1 = (s22_ * s1z_ - s12_ * s2z_) / det;
    const Scalar theta2 = (s11_ * s2z_ - s12_ * s1z_) / det;
    if (!control::is_finite(theta1) || !control::is_finite(theta2)) {
      return {Scalar{0}, Scalar{0}, FitStatus::non_finite};
    }
    return {theta1, theta2, FitStatus::ok};
  }

  std::uint32_t rows() const { return rows_; }

 private:
  Scalar s11_ = Scalar{0};
  Scalar s12_ = Scalar{0};
  Scalar s22_ = Scalar{0};
  Scalar s1z_ = Scalar{0};
  Scalar s2z_ = Scalar{0};
  std::uint32_t rows_ = 0;
  bool poisoned_ = false;
};

}  // namespace identification

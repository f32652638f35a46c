// Scalar recursive least squares with a forgetting factor (paper eq. 9-11), bounded.
//
// Model y = theta phi. At each new row the old rows are multiplied by rho, so their
// squares by rho^2, and
//   P(k+1)     = P(k) / (rho^2 + P(k) phi^2)
//   theta(k+1) = theta(k) + P(k+1) phi (y - phi theta(k)).
// This is exactly exponentially weighted batch least squares (tests check it against
// Eigen). Without excitation P grows by 1/rho^2 = 2.8x per step at rho = 0.6 and
// overflows single precision in about 90 steps, so P is kept in [P_min, P_max]
// (PX4 left this bound commented out; here it is enforced on every step), and an
// update from out-of-range input or with a non-finite result is never committed.
// bounds.covariance_max must not exceed kMaxCovariance.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

template <Real Scalar>
struct RlsBounds {
  Scalar covariance_min;
  Scalar covariance_max;
};

enum class RlsStepResult : std::uint8_t {
  ok,
  covariance_bounded,  // committable, with P clamped to its bounds
  rejected,            // not committable: an input out of range, or a non-finite result
};

template <Real Scalar>
class ForgettingRls {
 public:
  // The domain in which no intermediate can overflow even in float: |phi|, |y| up to
  // 1e9 with P at most kMaxCovariance and rho in (0, 1] gives P phi^2 <= 1e24.
  static constexpr Scalar kMaxInput = static_cast<Scalar>(1e9);
  static constexpr Scalar kMaxCovariance = static_cast<Scalar>(1e6);

  constexpr void initialise(Scalar estimate, Scalar covariance) {
    estimate_ = estimate;
    covariance_ = covariance;
    innovation_ = Scalar{0};
  }

  // Computes the step without committing it, so the caller can vet the result.
  struct Proposal {
    Scalar estimate;
    Scalar covariance;
    Scalar innovation;  // y - phi theta(k), before the update
    RlsStepResult result;
  };

  constexpr Proposal propose(Scalar regressor, Scalar output, Scalar forgetting_factor,
                             const RlsBounds<Scalar>& bounds) const {
    using control::is_finite;
    if (!is_finite(regressor) || !is_finite(output) || control::abs(regressor) > kMaxInput ||
        control::abs(output) > kMaxInput) {
      return {estimate_, covariance_, Scalar{0}, RlsStepResult::rejected};
    }
    const Scalar step_innovation = output - regressor * estimate_;
    const Scalar denominator =
        forgetting_factor * forgetting_factor + covariance_ * regressor * regressor;
    Scalar next_covariance = covariance_ / denominator;
    const Scalar next_estimate = estimate_ + next_covariance * regressor * step_innovation;
    if (!is_finite(step_innovation) || !is_finite(next_covariance) || !is_finite(next_estimate)) {
      return {estimate_, covariance_, Scalar{0}, RlsStepResult::rejected};
    }
    const Scalar bounded =
        control::clamp(next_covariance, bounds.covariance_min, bounds.covariance_max);
    const RlsStepResult result =
        bounded != next_covariance ? RlsStepResult::covariance_bounded : RlsStepResult::ok;
    next_covariance = bounded;
    return {next_estimate, next_covariance, step_innovation, result};
  }

  constexpr void commit(const Proposal& p) {
    estimate_ = p.estimate;
    covariance_ = p.covariance;
    innovation_ = p.innovation;
  }

  constexpr Scalar estimate() const { return estimate_; }
  constexpr Scalar covariance() const { return covariance_; }
  constexpr Scalar innovation() const { return innovation_; }

 private:
  Scalar estimate_ = Scalar{0};
  Scalar covariance_ = Scalar{1};
  Scalar innovation_ = Scalar{0};
};

}  // namespace identification

// Coefficients of the incremental PID (paper eq. 14):
//   u(k) = u(k-1) + p0 e(k) + p1 e(k-1) + p2 e(k-2).
// In the controller they are in rpm of speed reference per ampere of load-current
// error. The tuner also uses the same triple normalised by the loop gain K_N K_j,
// where it is dimensionless.
#pragma once

#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct PidCoefficients {
  Scalar p0;
  Scalar p1;
  Scalar p2;

  constexpr PidCoefficients scaled(Scalar factor) const {
    return {p0 * factor, p1 * factor, p2 * factor};
  }
  constexpr bool finite() const { return is_finite(p0) && is_finite(p1) && is_finite(p2); }
};

// The textbook parameters behind the coefficients, with T the sample period:
//   p0 = Kp (1 + T/T_I + T_D/T), p1 = -Kp - 2 p2, p2 = Kp T_D / T.
// The controller never needs them; they make a tuned result readable.
template <Real Scalar>
struct PidParameters {
  Scalar proportional_gain;  // Kp, same unit as the coefficients
  Scalar integral_time_s;    // T_I; +infinity when there is no integral action
  Scalar derivative_time_s;  // T_D
};

template <Real Scalar>
constexpr PidParameters<Scalar> to_parameters(const PidCoefficients<Scalar>& c,
                                              Scalar sample_period_s) {
  // cppcheck-suppress redundantAssignment ; nothing is assigned here (cppcheck 2.10 false positive)
  const Scalar kp = -(c.p1 + Scalar{2} * c.p2);
  const Scalar integral_gain = c.p0 + c.p1 + c.p2;  // Kp T / T_I
  const Scalar derivative_time_s = kp != Scalar{0} ? c.p2 * sample_period_s / kp : Scalar{0};
  const Scalar integral_time_s = integral_gain != Scalar{0}
                                     ? kp * sample_period_s / integral_gain
                                     : std::numeric_limits<Scalar>::infinity();
  return {kp, integral_time_s, derivative_time_s};
}

}  // namespace control

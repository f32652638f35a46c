// Stability of the identified closed loop, by the Jury (Schur-Cohn) step-down test.
#pragma once

#include <cstddef>

#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"
#include "control/tuning_model.hpp"

namespace control {

// Closed-loop characteristic polynomial of the identified model under the
// incremental PID, coefficients of q^0 .. q^-4:
//   C(q^-1) = A(q^-1) (1 - q^-1) + q^-1 B(q^-1) G(q^-1),
// with G the PID coefficients normalised by the loop gain K_N K_j.
template <Real Scalar>
struct CharacteristicPolynomial {
  static constexpr std::size_t kDegree = 4;
  Scalar c[kDegree + 1];
};

template <Real Scalar>
constexpr CharacteristicPolynomial<Scalar> closed_loop_characteristic(
    const TuningModel<Scalar>& m, const PidCoefficients<Scalar>& normalised) {
  const auto& g = normalised;
  return {{Scalar{1}, m.a1 - Scalar{1} + m.b0 * g.p0, m.a2 - m.a1 + m.b0 * g.p1 + m.b1 * g.p0,
           -m.a2 + m.b0 * g.p2 + m.b1 * g.p1, m.b1 * g.p2}};
}

// True when every root z of c[0] z^n + c[1] z^(n-1) + ... + c[n] satisfies |z| < radius.
// The step-down recursion needs no roots: the polynomial is stable if and only if every
// reflection coefficient k = d[n] / d[0] has |k| < 1. Scaling c[i] by radius^-i maps the
// circle of that radius onto the unit circle. Non-finite coefficients are unstable.
template <Real Scalar, std::size_t N>
constexpr bool roots_inside_radius(const Scalar (&c)[N], Scalar radius) {
  static_assert(N >= 1, "a polynomial has at least one coefficient");
  if (!is_finite(radius) || !(radius > Scalar{0})) {
    return false;
  }
  Scalar d[N] = {};
  Scalar scale = Scalar{1};
  for (std::size_t i = 0; i < N; ++i) {
    if (!is_finite(c[i])) {
      return false;
    }
    d[i] = c[i] * scale;
    scale /= radius;
  }
  if (!(abs(d[0]) > Scalar{0})) {
    return false;
  }
  for (std::size_t degree = N - 1; degree >= 1; --degree) {
    const Scalar k = d[degree] / d[0];
    if (!is_finite(k) || !(abs(k) < Scalar{1})) {
      return false;
    }
    Scalar next[N] = {};
    for (std::size_t i = 0; i < degree; ++i) {
      next[i] = d[i] - k * d[degree - i];
    }
    for (std::size_t i = 0; i < degree; ++i) {
      d[i] = next[i];
    }
  }
  return true;
}

template <Real Scalar>
constexpr bool closed_loop_stable(const TuningModel<Scalar>& m,
                                  const PidCoefficients<Scalar>& normalised,
                                  Scalar max_pole_radius) {
  return roots_inside_radius(closed_loop_characteristic(m, normalised).c, max_pole_radius);
}

}  // namespace control

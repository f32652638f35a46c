// The tuning criterion (paper eq. 15-17) for the identified loop, in normalised form.
//
// The loop seen by the error depends on the PID only through the loop gain times the
// coefficients, G = K_N K_j P, and du scales as 1/(K_N K_j). With a unit step reference
// and zero initial state the normalised loop is
//   I(k)  = -a1 I(k-1) - a2 I(k-2) + b0 v(k-1) + b1 v(k-2)
//   e(k)  = 1 - I(k)
//   dv(k) = g0 e(k) + g1 e(k-1) + g2 e(k-2),   v(k) = v(k-1) + dv(k)
// and the criterion is
//   J(G) = sum_{k=0..N} e(k)^2 + w dv(k)^2,   w = r / (K_N K_j n_base / I_base)^2,
// which is the paper's J in per-unit (e over I_base, du over n_base) for a 1 pu step.
// So the optimal G depends on the plant only through w: see self_tuner.hpp.
#pragma once

#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"
#include "control/tuning_model.hpp"

namespace control {

// A response larger than this is an unstable loop; the simulation stops before any
// value can overflow, so the cost is reported as +infinity instead.
template <Real Scalar>
inline constexpr Scalar kDivergedResponse = static_cast<Scalar>(1e6);

// J with its Gauss-Newton linearisation: gradient = dJ/dG / 2, normal = the
// Gauss-Newton approximation of the Hessian / 2 (symmetric, positive semi-definite).
template <Real Scalar>
struct StepCostLinearisation {
  Scalar cost;
  Scalar gradient[3];
  Scalar normal[3][3];
  bool diverged;
};

namespace detail {

// The loop is time-invariant and starts from rest, and g_j acts on e(k - j), so the
// sensitivity to g_j is the sensitivity to g_0 delayed by j samples: one recursion
// gives all three. de[i] = de(k-i)/dg_0, ddv[i] = d dv(k-i)/dg_0; s_* are d/dg_0 of
// the current and the input v at k-1 and k-2. Accumulated in a local object, not in
// the result, so they can live in registers.
template <Real Scalar>
struct StepSensitivities {
  Scalar s_current[2] = {};
  Scalar s_input[2] = {};
  Scalar de[3] = {};
  Scalar ddv[3] = {};
  Scalar gradient[3] = {};
  Scalar normal[3][3] = {};

  // One sample on: the error e_k and the input step dv_k of the response at k.
  constexpr void advance(const TuningModel<Scalar>& m, const PidCoefficients<Scalar>& g,
                         Scalar weight, Scalar e_k, Scalar dv_k) {
    const Scalar di =
        -m.a1 * s_current[0] - m.a2 * s_current[1] + m.b0 * s_input[0] + m.b1 * s_input[1];
    de[2] = de[1];
    de[1] = de[0];
    de[0] = -di;
    ddv[2] = ddv[1];
    ddv[1] = ddv[0];
    ddv[0] = e_k + g.p0 * de[0] + g.p1 * de[1] + g.p2 * de[2];
    s_current[1] = s_current[0];
    s_current[0] = di;
    s_input[1] = s_input[0];
    s_input[0] += ddv[0];
    for (int a = 0; a < 3; ++a) {
      gradient[a] += e_k * de[a] + weight * dv_k * ddv[a];
      for (int b = a; b < 3; ++b) {  // upper triangle; mirrored in store()
        normal[a][b] += de[a] * de[b] + weight * ddv[a] * ddv[b];
      }
    }
  }
  constexpr void store(StepCostLinearisation<Scalar>& out) const {
    for (int a = 0; a < 3; ++a) {
      out.gradient[a] = gradient[a];
      for (int b = 0; b < 3; ++b) {
        out.normal[a][b] = b >= a ? normal[a][b] : normal[b][a];
      }
    }
  }
};

template <Real Scalar, bool kWithSensitivities>
constexpr StepCostLinearisation<Scalar> simulate_step(const TuningModel<Scalar>& m,
                                                      const PidCoefficients<Scalar>& g,
                                                      Scalar weight, int horizon) {
  StepCostLinearisation<Scalar> out{};
  // Histories: index 0 is k-1, index 1 is k-2.
  Scalar current[2] = {};
  Scalar input[2] = {};
  Scalar error[2] = {};
  StepSensitivities<Scalar> sensitivities;
  Scalar cost = Scalar{0};
  for (int k = 0; k <= horizon; ++k) {
    const Scalar i_k = -m.a1 * current[0] - m.a2 * current[1] + m.b0 * input[0] + m.b1 * input[1];
    if (!(abs(i_k) < kDivergedResponse<Scalar>)) {
      out.cost = std::numeric_limits<Scalar>::infinity();
      out.diverged = true;
      return out;
    }
    const Scalar e_k = Scalar{1} - i_k;
    const Scalar dv_k = g.p0 * e_k + g.p1 * error[0] + g.p2 * error[1];
    cost += e_k * e_k + weight * dv_k * dv_k;
    if constexpr (kWithSensitivities) {
      sensitivities.advance(m, g, weight, e_k, dv_k);
    }
    current[1] = current[0];
    current[0] = i_k;
    error[1] = error[0];
    error[0] = e_k;
    input[1] = input[0];
    input[0] += dv_k;
  }
  out.cost = cost;
  if constexpr (kWithSensitivities) {
    sensitivities.store(out);
  }
  return out;
}

}  // namespace detail

// J alone. +infinity when the response diverges within the horizon.
template <Real Scalar>
constexpr Scalar step_cost(const TuningModel<Scalar>& m, const PidCoefficients<Scalar>& normalised,
                           Scalar weight, int horizon) {
  return detail::simulate_step<Scalar, false>(m, normalised, weight, horizon).cost;
}

template <Real Scalar>
constexpr StepCostLinearisation<Scalar> step_cost_linearisation(
    const TuningModel<Scalar>& m, const PidCoefficients<Scalar>& normalised, Scalar weight,
    int horizon) {
  return detail::simulate_step<Scalar, true>(m, normalised, weight, horizon);
}

}  // namespace control

// A fixed number of Levenberg-Marquardt steps on the normalised criterion J(G).
//
// Used twice: many steps once, when the tuner builds its table, and a few steps on
// every 40 ms tick to polish the interpolated table value. The iteration count is a
// parameter, never a convergence test, so the worst-case time is known. A step is
// taken only if it lowers J and keeps every closed-loop pole inside max_pole_radius,
// so the result is never worse, nor less stable, than the start.
#pragma once

#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"
#include "control/stability.hpp"
#include "control/step_cost.hpp"
#include "control/tuning_model.hpp"

namespace control {

template <Real Scalar>
struct RefinementProblem {
  TuningModel<Scalar> model;
  Scalar weight;  // w = r / g_pu^2
  int horizon;    // N
  Scalar max_pole_radius;
};

template <Real Scalar>
struct RefinementResult {
  PidCoefficients<Scalar> normalised;
  Scalar cost;
  int accepted_steps;
};

namespace detail {

// Solves (N + mu diag(N)) x = -g by LDL^T; false when the damped matrix is not
// positive definite (then the caller raises mu).
template <Real Scalar>
constexpr bool solve_damped(const Scalar (&normal)[3][3], const Scalar (&gradient)[3], Scalar mu,
                            Scalar (&x)[3]) {
  Scalar a[3][3] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      a[i][j] = normal[i][j];
    }
    // Marquardt scaling, with a floor so a flat direction still gets damped.
    a[i][i] += mu * max(normal[i][i], static_cast<Scalar>(1e-6));
  }
  Scalar l[3][3] = {};
  Scalar d[3] = {};
  for (int j = 0; j < 3; ++j) {
    Scalar dj = a[j][j];
    for (int k = 0; k < j; ++k) {
      dj -= l[j][k] * l[j][k] * d[k];
    }
    if (!(dj > Scalar{0}) || !is_finite(dj)) {
      return false;
    }
    d[j] = dj;
    l[j][j] = Scalar{1};
    for (int i = j + 1; i < 3; ++i) {
      Scalar lij = a[i][j];
      for (int k = 0; k < j; ++k) {
        lij -= l[i][k] * l[j][k] * d[k];
      }
      l[i][j] = lij / dj;
    }
  }
  Scalar y[3] = {};
  for (int i = 0; i < 3; ++i) {
    y[i] = -gradient[i];
    for (int k = 0; k < i; ++k) {
      y[i] -= l[i][k] * y[k];
    }
  }
  for (int i = 2; i >= 0; --i) {
    x[i] = y[i] / d[i];
    for (int k = i + 1; k < 3; ++k) {
      x[i] -= l[k][i] * x[k];
    }
  }
  return is_finite(x[0]) && is_finite(x[1]) && is_finite(x[2]);
}

}  // namespace detail

// Refines a stable start. If the start is unstable or diverges, it is returned as is
// with cost +infinity, and the caller must not use it. Never inlined: at -O3 GCC put a
// copy at each of the tuner's four calls, 2 to 3 KB of the MCU's flash apiece, for a
// call's cost against a refinement's thousands of instructions.
template <Real Scalar>
[[gnu::noinline]] constexpr RefinementResult<Scalar> refine_gains(
    const RefinementProblem<Scalar>& problem, const PidCoefficients<Scalar>& start,
    int iterations) {
  constexpr Scalar kInitialDamping = static_cast<Scalar>(1e-3);
  constexpr Scalar kDampingDown = static_cast<Scalar>(0.3);
  constexpr Scalar kDampingUp = Scalar{10};
  constexpr Scalar kMaxDamping = static_cast<Scalar>(1e8);
  constexpr Scalar kConverged = Scalar{16} * std::numeric_limits<Scalar>::epsilon();
  RefinementResult<Scalar> result{start, std::numeric_limits<Scalar>::infinity(), 0};
  if (!start.finite() || !closed_loop_stable(problem.model, start, problem.max_pole_radius)) {
    return result;
  }
  auto here = step_cost_linearisation(problem.model, start, problem.weight, problem.horizon);
  if (here.diverged) {
    return result;
  }
  result.cost = here.cost;
  Scalar mu = kInitialDamping;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    Scalar step[3] = {};
    if (!detail::solve_damped(here.normal, here.gradient, mu, step)) {
      mu = min(mu * kDampingUp, kMaxDamping);
      continue;
    }
    const PidCoefficients<Scalar> candidate{result.normalised.p0 + step[0],
                                            result.normalised.p1 + step[1],
                                            result.normalised.p2 + step[2]};
    bool accepted = false;
    if (closed_loop_stable(problem.model, candidate, problem.max_pole_radius)) {
      // After the last step no further linearisation is needed: J alone decides.
      const bool last = iteration + 1 == iterations;
      const auto there =
          last ? StepCostLinearisation<Scalar>{step_cost(problem.model, candidate, problem.weight,
                                                         problem.horizon),
                                               {},
                                               {},
                                               false}
               : step_cost_linearisation(problem.model, candidate, problem.weight, problem.horizon);
      if (is_finite(there.cost) && there.cost < result.cost) {
        // A step that gains no more than the scalar's rounding has converged: the next
        // ones would only move the gains within it.
        const bool converged = result.cost - there.cost <= kConverged * result.cost;
        result.normalised = candidate;
        result.cost = there.cost;
        ++result.accepted_steps;
        here = there;
        accepted = true;
        if (converged) {
          break;
        }
      }
    }
    mu = accepted ? max(mu * kDampingDown, static_cast<Scalar>(1e-9))
                  : min(mu * kDampingUp, kMaxDamping);
  }
  return result;
}

}  // namespace control

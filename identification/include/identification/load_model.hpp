// The feed-to-load model the estimator fits (paper section 3.1, corrected).
//
// Continuous: T_j dI_A/dt + I_A = K_j n, with I_A the saw load current above no-load [A],
// n the carriage drive speed [rpm] and K_j [A/rpm]. Sampled every T with the speed held
// over each interval (zero-order hold), the exact difference equation is
//   y(k) = I_A(k) - a I_A(k-1) = K_j (1 - a) n(k-1),   a = exp(-T / T_j).
// The paper instead z-transforms K_j/(T_j s + 1) without the hold and the sampling
// period, which gives y(k) = (K_j / T_j) n(k): dimensionally a rate where a per-sample
// gain belongs. Least squares on data from the real plant then finds K_j / T_j close to
// (1 - a) K_j, so the paper's K_j = theta T_j comes out (1 - a) T_j / 1 s = 0.035 times
// the true value, 28x too small at T = 40 ms, T_j = 0.15 s. It is kept selectable
// (paper_literal) for comparison only.
//
// Both forms are written as y(k) = K_j phi(k), so the estimator's parameter is K_j
// itself in either case: the paper's theta is K_j / T_j, a fixed rescaling, which
// leaves the least-squares and RLS estimates the same up to that factor.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

enum class ModelForm : std::uint8_t {
  zero_order_hold,  // y(k) = K_j (1 - a) n(k-1): the default, consistent with the tuner
  paper_literal,    // y(k) = (K_j / T_j) n(k): eq. 3-6 as printed, never the default
};

template <Real Scalar>
struct LoadModel {
  Scalar pole;               // a = exp(-T / T_j)
  Scalar regressor_per_rpm;  // phi(k) = regressor_per_rpm * n(k - lag)
  bool uses_previous_speed;  // lag 1 (zero-order hold) or lag 0 (paper literal)
};

template <Real Scalar>
constexpr LoadModel<Scalar> make_load_model(Scalar sample_period_s, Scalar load_time_constant_s,
                                            ModelForm form) {
  const Scalar pole = control::exp(-sample_period_s / load_time_constant_s);
  if (form == ModelForm::paper_literal) {
    return {pole, Scalar{1} / load_time_constant_s, false};
  }
  return {pole, Scalar{1} - pole, true};
}

// One noise-free step of the sampled model: I_A(k) from I_A(k-1) and the speed that
// the model's regressor uses. Tests and the bench's reference use it.
template <Real Scalar>
constexpr Scalar predict_load_current(const LoadModel<Scalar>& m, Scalar kj_a_per_rpm,
                                      Scalar previous_current_a, Scalar regressor_speed_rpm) {
  return m.pole * previous_current_a + kj_a_per_rpm * m.regressor_per_rpm * regressor_speed_rpm;
}

}  // namespace identification

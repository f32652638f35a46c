// The discrete model the self-tuner optimises over (paper section 3.2, eq. 13).
//
// Plant from the speed reference u [rpm] to the saw load current I_A [A]:
//   G(s) = K_N K_j / ((T_N s + 1)(T_j s + 1)),
// held by a zero-order hold with period T:
//   A(q^-1) I(k) = q^-1 K_N K_j B(q^-1) u(k),
//   A = 1 + a1 q^-1 + a2 q^-2,  B = b0 + b1 q^-1  (B(1) = A(1): unit DC gain).
// The paper's b0, b1 and a1 are the zero-order-hold values; its printed a2 is garbled
// and is read here as exp(-T (1/T_j + 1/T_N)).
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct TuningModel {
  Scalar a1;
  Scalar a2;
  Scalar b0;
  Scalar b1;
};

enum class ModelError : std::uint8_t {
  none,
  sample_period_out_of_range,
  time_constant_out_of_range,
};

template <Real Scalar>
struct TuningModelResult {
  TuningModel<Scalar> model;
  ModelError error;
};

namespace detail {

// Unit-step response of 1/((tau1 s + 1)(tau2 s + 1)) at time t, written so that it
// does not cancel when tau1 == tau2:
//   y(t) = 1 - (tau1 e1 - tau2 e2) / (tau1 - tau2)
//        = 1 - e1 - e2 (t / tau1) exprel(t (tau1 - tau2) / (tau1 tau2)).
// y is symmetric in the time constants; ordering tau1 <= tau2 keeps the exprel
// argument non-positive, so nothing overflows however far apart they are.
template <Real Scalar>
constexpr Scalar second_order_step(Scalar t, Scalar tau_a, Scalar tau_b) {
  const Scalar tau1 = min(tau_a, tau_b);
  const Scalar tau2 = max(tau_a, tau_b);
  const Scalar e1 = exp(-t / tau1);
  const Scalar e2 = exp(-t / tau2);
  const Scalar z = t * (tau1 - tau2) / (tau1 * tau2);
  return Scalar{1} - e1 - e2 * (t / tau1) * exprel(z);
}

}  // namespace detail

// Zero-order-hold discretisation. T, T_N and T_j are in seconds, see in_time_range.
template <Real Scalar>
constexpr TuningModelResult<Scalar> discretise_tuning_model(Scalar sample_period_s,
                                                            Scalar speed_loop_time_constant_s,
                                                            Scalar load_time_constant_s) {
  TuningModelResult<Scalar> result{{Scalar{0}, Scalar{0}, Scalar{0}, Scalar{0}}, ModelError::none};
  if (!in_time_range(sample_period_s)) {
    result.error = ModelError::sample_period_out_of_range;
    return result;
  }
  if (!in_time_range(speed_loop_time_constant_s) || !in_time_range(load_time_constant_s)) {
    result.error = ModelError::time_constant_out_of_range;
    return result;
  }
  const Scalar t = sample_period_s;
  const Scalar pole_speed = exp(-t / speed_loop_time_constant_s);
  const Scalar pole_load = exp(-t / load_time_constant_s);
  const Scalar step_1 =
      detail::second_order_step(t, speed_loop_time_constant_s, load_time_constant_s);
  const Scalar step_2 =
      detail::second_order_step(Scalar{2} * t, speed_loop_time_constant_s, load_time_constant_s);
  auto& m = result.model;
  m.a1 = -(pole_speed + pole_load);
  m.a2 = exp(-t * (Scalar{1} / load_time_constant_s + Scalar{1} / speed_loop_time_constant_s));
  // y(1) = b0 and y(2) = -a1 y(1) + b0 + b1 for a unit step from rest.
  m.b0 = step_1;
  m.b1 = step_2 + (m.a1 - Scalar{1}) * step_1;
  return result;
}

}  // namespace control

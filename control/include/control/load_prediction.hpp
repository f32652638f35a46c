// For a first-order lag T dI/dt + I = K n, I + T dI/dt is K n: the load the present
// speed settles to. T dI/dt from two samples of the load a period apart; the fast
// back-off, the 5 ms knot watch and the entry guard all judge a knot by I plus it.
#pragma once

#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
constexpr Scalar lag_rise_a(Scalar load_a, Scalar previous_load_a, Scalar lag_s, Scalar period_s) {
  return lag_s * (load_a - previous_load_a) / period_s;
}

}  // namespace control

// Type-II design of the speed PI from the drive's data, by the minimum-resonance
// criterion of the paper's own reference [2] (Chen Boshi, "Automatic Control Systems").
//
// The speed loop sees an integrating mechanical plant behind the current loop:
//   n(s) / u(s) = K_m / (s (T_sigma s + 1)),
// where K_m is the acceleration per unit of PI output [rpm/s per unit] and T_sigma
// lumps the small lags: the current loop 2 T_DS, the tachometer filter and half a
// sample of the 5 ms loop. With the PI kn (1 + 1/(tau_n s)) the open loop is
//   L(s) = (kn K_m / tau_n) (tau_n s + 1) / (s^2 (T_sigma s + 1)),
// and the criterion with span h puts tau_n = h T_sigma and
//   kn K_m / tau_n = (h + 1) / (2 h^2 T_sigma^2),
// which gives the smallest closed-loop resonance peak possible for that h,
// Mr = (h + 1) / (h - 1), and a phase margin of about 41 deg for h = 5.
//
// The paper's printed kn = 10.7, tau_n = 0.014 s cannot be such a design: its zero
// 1/tau_n sits almost on the current-loop pole 1/(2 T_DS) (h = 1.05), so whatever the
// gain the phase of L never rises more than about 1.4 deg above -180 deg. The tests
// show both numbers.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct SpeedLoopPlant {
  Scalar acceleration_rpm_per_s_per_unit;  // K_m
  Scalar small_time_constant_s;            // T_sigma
};

template <Real Scalar>
struct SpeedPiDesign {
  Scalar gain;             // kn, PI output units per rpm of speed error
  Scalar integral_time_s;  // tau_n
  bool valid;
};

template <Real Scalar>
constexpr SpeedPiDesign<Scalar> design_symmetric_optimum(const SpeedLoopPlant<Scalar>& plant,
                                                         Scalar span_h) {
  const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
  if (!positive(plant.acceleration_rpm_per_s_per_unit) || !positive(plant.small_time_constant_s) ||
      !is_finite(span_h) || !(span_h > Scalar{1})) {
    return {Scalar{0}, Scalar{0}, false};
  }
  const Scalar t_sigma = plant.small_time_constant_s;
  const Scalar integral_time_s = span_h * t_sigma;
  const Scalar loop_gain = (span_h + Scalar{1}) / (Scalar{2} * span_h * span_h * t_sigma * t_sigma);
  return {loop_gain * integral_time_s / plant.acceleration_rpm_per_s_per_unit, integral_time_s,
          true};
}

// The 63 % time of the closed speed loop for a reference step, the T_N that the load
// loop's tuning model takes as the speed loop's equivalent lag. The discrete PI (period
// T, the incremental form of incremental_pi.hpp) is closed around the plant above,
// simulated in steps of T / kSubsteps, exactly for an output held over each; T_sigma here is the
// continuous part only (the hold's half sample is in the simulation itself). A type-II
// loop overshoots, so the first crossing of 63 % is its T_N, interpolated between steps.
// Invalid when the data are not positive or 63 % is not reached within kMaxSamples.
template <Real Scalar>
struct RiseTime {
  Scalar time_s;
  bool valid;
};

template <Real Scalar>
constexpr RiseTime<Scalar> closed_loop_rise_time(const SpeedLoopPlant<Scalar>& plant,
                                                 const SpeedPiDesign<Scalar>& pi,
                                                 Scalar sample_period_s) {
  constexpr int kSubsteps = 5;
  constexpr int kMaxSamples = 200;
  constexpr Scalar kLevel = static_cast<Scalar>(0.63);
  const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
  if (!positive(plant.acceleration_rpm_per_s_per_unit) || !positive(plant.small_time_constant_s) ||
      !positive(pi.gain) || !positive(pi.integral_time_s) || !positive(sample_period_s)) {
    return {Scalar{0}, false};
  }
  const Scalar h = sample_period_s / static_cast<Scalar>(kSubsteps);
  const Scalar lag_step = Scalar{1} - exp(-h / plant.small_time_constant_s);
  const Scalar p0 = pi.gain * (Scalar{1} + sample_period_s / pi.integral_time_s);
  Scalar speed = Scalar{0};
  Scalar current = Scalar{0};
  Scalar output = Scalar{0};
  Scalar previous_error = Scalar{0};
  for (int k = 0; k < kMaxSamples; ++k) {
    const Scalar error = Scalar{1} - speed;
    output += p0 * error - pi.gain * previous_error;
    previous_error = error;
    for (int j = 0; j < kSubsteps; ++j) {
      const Scalar before = speed;
      // The lag's current integrated exactly over the substep, then the lag itself.
      const Scalar charge =
          output * h - (output - current) * plant.small_time_constant_s * lag_step;
      speed += plant.acceleration_rpm_per_s_per_unit * charge;
      current += (output - current) * lag_step;
      if (speed >= kLevel) {
        const Scalar fraction = (kLevel - before) / (speed - before);
        const Scalar steps = static_cast<Scalar>(k * kSubsteps + j) + fraction;
        return {steps * h, true};
      }
    }
  }
  return {Scalar{0}, false};
}

}  // namespace control

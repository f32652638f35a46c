// The 5 ms speed-loop PI in the paper's incremental form (eq. 1):
//   du(k) = kn ((1 + T/tau_n) e(k) - e(k-1)),  u(k) = u(k-1) + du(k).
// It is the incremental PID with p0 = kn (1 + T/tau_n), p1 = -kn, p2 = 0, so it shares
// the limits and the structural anti-windup: when u sits on a limit and e changes
// sign, du = kn((1 + T/tau_n) e(k) - e(k-1)) has the sign of e(k), so u leaves the
// limit on that very step.
#pragma once

#include <cstdint>

#include "control/incremental_pid.hpp"
#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"

namespace control {

template <Real Scalar>
struct PiConfig {
  Scalar gain;             // kn, output units per input unit
  Scalar integral_time_s;  // tau_n
  Scalar sample_period_s;  // T
  OutputLimits<Scalar> limits;
};

enum class PiConfigError : std::uint8_t {
  none,
  non_positive_gain,
  non_positive_integral_time,
  non_positive_sample_period,
  invalid_limits,
};

template <Real Scalar>
constexpr PiConfigError validate(const PiConfig<Scalar>& c) {
  const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
  if (!positive(c.gain)) {
    return PiConfigError::non_positive_gain;
  }
  if (!positive(c.integral_time_s)) {
    return PiConfigError::non_positive_integral_time;
  }
  if (!positive(c.sample_period_s)) {
    return PiConfigError::non_positive_sample_period;
  }
  if (!c.limits.valid()) {
    return PiConfigError::invalid_limits;
  }
  return PiConfigError::none;
}

template <Real Scalar>
constexpr PidCoefficients<Scalar> pi_coefficients(Scalar gain, Scalar integral_time_s,
                                                  Scalar sample_period_s) {
  return {gain * (Scalar{1} + sample_period_s / integral_time_s), -gain, Scalar{0}};
}

template <Real Scalar>
class IncrementalPi {
 public:
  // A configuration that fails validate() gives zero gains and a zero output band:
  // the output stays at 0 and config_error() says why.
  explicit constexpr IncrementalPi(const PiConfig<Scalar>& config)
      : error_(validate(config)),
        coefficients_(
            error_ == PiConfigError::none
                ? pi_coefficients(config.gain, config.integral_time_s, config.sample_period_s)
                : PidCoefficients<Scalar>{Scalar{0}, Scalar{0}, Scalar{0}}),
        law_(error_ == PiConfigError::none
                 ? config.limits
                 : OutputLimits<Scalar>{Scalar{0}, Scalar{0}, Scalar{1}, Scalar{1}}) {}

  constexpr void initialise(Scalar output, Scalar error) { law_.switch_in(output, error); }
  constexpr Scalar step(Scalar error) { return law_.step(error, coefficients_); }
  constexpr void shift(Scalar delta) { law_.shift(delta); }

  constexpr Scalar output() const { return law_.output(); }
  constexpr PidStepStatus status() const { return law_.status(); }
  constexpr bool at_limit() const { return law_.at_limit(); }
  constexpr PiConfigError config_error() const { return error_; }
  constexpr const PidCoefficients<Scalar>& coefficients() const { return coefficients_; }

 private:
  PiConfigError error_;
  PidCoefficients<Scalar> coefficients_;
  IncrementalPid<Scalar> law_;
};

}  // namespace control

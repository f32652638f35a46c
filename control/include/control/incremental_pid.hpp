// The incremental (velocity-form) PID law of the paper's eq. 14, with limits:
//   du(k) = p0 e(k) + p1 e(k-1) + p2 e(k-2),  u(k) = sat(u(k-1) + rate_limit(du(k))).
// The state is the output actually applied, so nothing accumulates past a limit
// (anti-windup is structural) and retuning p between steps causes no bump.
// The 5 ms speed PI (eq. 1) is the same law with p2 = 0: see incremental_pi.hpp.
#pragma once

#include <cstdint>
#include <limits>

#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"

namespace control {

template <Real Scalar>
struct OutputLimits {
  Scalar minimum;
  Scalar maximum;
  // Largest rise and fall of u per sample, in output units; +infinity for none. A feed
  // controller backs off faster than it recovers, so the two differ.
  Scalar max_rise = std::numeric_limits<Scalar>::infinity();
  Scalar max_fall = std::numeric_limits<Scalar>::infinity();

  constexpr bool valid() const {
    return is_finite(minimum) && is_finite(maximum) && minimum <= maximum && max_rise == max_rise &&
           max_fall == max_fall && max_rise > Scalar{0} && max_fall > Scalar{0};
  }
};

enum class PidStepStatus : std::uint8_t {
  ok,
  rate_limited,    // du was cut to max_rise or -max_fall
  output_limited,  // u sits on minimum or maximum
  held,            // error or coefficients not finite or absurd: output held, history untouched
};

template <Real Scalar>
class IncrementalPid {
 public:
  // Invalid limits are replaced by a zero band (output pinned at 0) and reported by
  // limits_valid(), so a corrupt parameter can never leave the output unbounded.
  explicit constexpr IncrementalPid(const OutputLimits<Scalar>& limits) { set_limits(limits); }

  constexpr bool set_limits(const OutputLimits<Scalar>& limits) {
    limits_valid_ = limits.valid();
    limits_ =
        limits_valid_ ? limits : OutputLimits<Scalar>{Scalar{0}, Scalar{0}, Scalar{1}, Scalar{1}};
    output_ = clamp(output_, limits_.minimum, limits_.maximum);
    return limits_valid_;
  }

  // Bumpless switch-in: the next output starts from `output` (for example the entry
  // speed, or what the analog backup is commanding), and the error history is filled
  // with the present error so that the first step carries integral action only.
  constexpr void switch_in(Scalar output, Scalar error) {
    output_ = is_finite(output) ? clamp(output, limits_.minimum, limits_.maximum) : limits_.minimum;
    // The history must be in the step's domain too: an absurd error kept here would make
    // the next step's products overflow to inf - inf.
    const Scalar e = in_domain(error) ? error : Scalar{0};
    error_[0] = e;
    error_[1] = e;
    status_ = PidStepStatus::ok;
  }

  constexpr Scalar step(Scalar error, const PidCoefficients<Scalar>& c) {
    if (!in_domain(error) || !in_domain(c.p0) || !in_domain(c.p1) || !in_domain(c.p2)) {
      status_ = PidStepStatus::held;
      return output_;
    }
    const Scalar increment = c.p0 * error + c.p1 * error_[0] + c.p2 * error_[1];
    error_[1] = error_[0];
    error_[0] = error;
    const Scalar limited = clamp(increment, -limits_.max_fall, limits_.max_rise);
    const Scalar unclamped = output_ + limited;
    output_ = clamp(unclamped, limits_.minimum, limits_.maximum);
    if (output_ != unclamped) {
      status_ = PidStepStatus::output_limited;
    } else if (limited != increment) {
      status_ = PidStepStatus::rate_limited;
    } else {
      status_ = PidStepStatus::ok;
    }
    return output_;
  }

  // A feed-forward's change, added to the output between steps, within the limits; the
  // error history stays, so the next step's increment is the feedback's alone.
  constexpr void shift(Scalar delta) {
    if (in_domain(delta)) {
      output_ = clamp(output_ + delta, limits_.minimum, limits_.maximum);
    }
  }
  constexpr Scalar output() const { return output_; }
  constexpr PidStepStatus status() const { return status_; }
  constexpr bool at_limit() const {
    return output_ <= limits_.minimum || output_ >= limits_.maximum;
  }
  constexpr bool limits_valid() const { return limits_valid_; }
  constexpr const OutputLimits<Scalar>& limits() const { return limits_; }

 private:
  OutputLimits<Scalar> limits_{Scalar{0}, Scalar{0}, Scalar{1}, Scalar{1}};
  Scalar output_ = Scalar{0};
  Scalar error_[2] = {Scalar{0}, Scalar{0}};  // e(k-1), e(k-2)
  // Inside this every product and sum of step() is finite even in float
  // (3 * 1e15 * 1e15 < 3.4e38), so no input can make it overflow.
  static constexpr Scalar kMaxMagnitude = static_cast<Scalar>(1e15);
  static constexpr bool in_domain(Scalar v) { return is_finite(v) && abs(v) <= kMaxMagnitude; }

  PidStepStatus status_ = PidStepStatus::ok;
  bool limits_valid_ = false;
};

}  // namespace control

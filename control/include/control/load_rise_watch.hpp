// The knot watch of the 5 ms loop: the same test as the fast back-off's
// (load_back_off.hpp), on each mains cycle the waveform path closes rather than on the
// 40 ms window's mean. A window's mean shows a knot half a window late, and the 40 ms
// loop acts only at the window's end: on paper-fig6 the first cycle that shows the knot
// closes 20 ms before the window that contains it, and the carriage can brake
// 0.25 m/min in each of those 5 ms ticks.
//
// It works on the mean of the last two cycles: with an even number of waveform samples
// per cycle, consecutive cycles alternate in their sampling phase, and their RMS values
// by a few tenths of a percent; a pair cancels that, and the derivative of it, which the
// lag multiplies by T_j / 20 ms = 6, would otherwise be a false knot. Then, as in the
// back-off, the load the present speed settles to is I + T_j dI/dt, and a knot is that
// prediction over the setpoint by the margin, with the gain it implies over the 40 ms
// loop's K_j by as much. Its answer is a ceiling on the feed, the speed scaled by
// setpoint / predicted, for the caller to hold until the 40 ms loop has seen the cycles.
// Each pair also gives the gain of the wood in the blade: the prediction over the pair's
// mean speed, which the caller weighs against the 40 ms loop's estimate.
// Numbers in, numbers out.
#pragma once

#include <cstdint>

#include "control/load_prediction.hpp"
#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct RiseWatchInput {
  Scalar load_a;        // the cycle's load, in the 40 ms loop's measure
  Scalar cycle_s;       // its length
  Scalar speed_rpm;     // the carriage's speed now
  Scalar cycle_rpm;     // and its mean over the cycle
  Scalar setpoint_a;    // in the same measure, after the override
  Scalar kj_a_per_rpm;  // the 40 ms loop's K_j
  Scalar load_lag_s;    // T_j
  Scalar margin;        // a share of the setpoint, and of K_j
};

template <Real Scalar>
class LoadRiseWatch {
 public:
  // Out of the cut, or a cycle lost: the pairs start again.
  void reset() { *this = LoadRiseWatch{}; }

  // The latest pair's gain of the wood [A/rpm], 0 for none yet.
  Scalar wood_gain_a_per_rpm() const { return gain_a_per_rpm_; }

  // One closed cycle: the feed ceiling the cycles ask for [rpm], or 0 for none.
  Scalar step(const RiseWatchInput<Scalar>& in) {
    if (!valid(in)) {
      reset();
      return Scalar{0};
    }
    const Scalar pair_a = Scalar{0.5} * (in.load_a + last_cycle_a_);
    const Scalar pair_rpm = Scalar{0.5} * (in.cycle_rpm + last_cycle_rpm_);
    // Pair to pair is one cycle on: the derivative spans one cycle.
    const Scalar predicted_a = pair_a + lag_rise_a(pair_a, last_pair_a_, in.load_lag_s, in.cycle_s);
    const bool primed = cycles_ >= 2U;
    last_cycle_a_ = in.load_a;
    last_cycle_rpm_ = in.cycle_rpm;
    last_pair_a_ = pair_a;
    cycles_ = cycles_ < 2U ? cycles_ + 1U : cycles_;
    gain_a_per_rpm_ = primed ? predicted_a / pair_rpm : Scalar{0};
    const Scalar over = Scalar{1} + in.margin;
    if (!primed || !(pair_a > in.setpoint_a) || !(predicted_a > over * in.setpoint_a) ||
        !(predicted_a > over * in.kj_a_per_rpm * in.speed_rpm)) {
      return Scalar{0};
    }
    return in.speed_rpm * in.setpoint_a / predicted_a;
  }

 private:
  static bool valid(const RiseWatchInput<Scalar>& in) {
    const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
    return is_finite(in.load_a) && positive(in.cycle_s) && positive(in.speed_rpm) &&
           positive(in.setpoint_a) && positive(in.kj_a_per_rpm) && positive(in.load_lag_s) &&
           positive(in.margin) && positive(in.cycle_rpm);
  }

  Scalar last_cycle_a_ = Scalar{0};
  Scalar last_cycle_rpm_ = Scalar{0};
  Scalar last_pair_a_ = Scalar{0};
  Scalar gain_a_per_rpm_ = Scalar{0};
  std::uint32_t cycles_ = 0;  // cycles seen, up to the two a derivative needs
};

}  // namespace control

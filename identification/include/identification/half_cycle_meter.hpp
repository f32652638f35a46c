// The mean square current over the last half mains cycle, once per 5 ms tick, for the knot
// watch.
//
// A whole cycle (cycle_meter.hpp) shows a knot only when it closes, up to 20 ms after the
// knot entered, and its mean lags by 10 ms more. Over any half period the square of a
// sine has its mean exactly, whatever the phase it starts at, and so has the square of a
// sine with odd harmonics (every term of i^2 but the constant is a multiple of twice the
// mains frequency). Two 5 ms ticks are half a cycle at 50 Hz (timing.hpp asserts four
// ticks to a cycle), so the samples of this tick and the last give a true RMS every tick,
// 5 ms behind on average.
//
// Off the nominal frequency two ticks are not quite half a period, and what is left of the
// ripple changes sign from one tick to the next (the window moves by half its period): the
// watch's pairs of consecutive values cancel it to first order, and its derivative spans
// two ticks, one period of the ripple (load_rise_watch.hpp). What is left grows with the
// square of the frequency's error: within EN 50160's 1 % for a grid it puts less than 1 %
// of the current into the watch's prediction, a tenth of its margin (the unit test). The
// converter's offset does not cancel over a half cycle (a half sine's mean is not zero),
// so it is taken out with the whole cycles' mean.
//
// Numbers in, numbers out: the caller sums its tick's samples.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

// One tick's samples: the sum of the squares of the current less the converter's offset,
// which the caller takes from the whole cycles (cycle_meter.hpp), and their count.
template <Real Scalar>
struct TickSums {
  Scalar current_sq_a2;
  std::uint32_t count;
};

template <Real Scalar>
class HalfCycleMeter {
 public:
  // Samples were lost: the next tick starts a half cycle.
  void reset() { last_count_ = 0; }

  // One tick's sums: the mean square over this tick and the last [A^2], the RMS's square
  // (the caller takes the root only when it watches), or 0 when the last brought no
  // samples or a different number (samples lost, or a board whose ticks are not half a
  // cycle apart in samples).
  Scalar step(const TickSums<Scalar>& tick) {
    const bool whole = last_count_ != 0U && tick.count == last_count_;
    const Scalar sum_sq_a2 = tick.current_sq_a2 + last_sum_sq_a2_;
    last_sum_sq_a2_ = tick.current_sq_a2;
    last_count_ = static_cast<std::uint16_t>(tick.count <= kMaxCount ? tick.count : 0U);
    // Finite first: an ordered comparison with a NaN raises the invalid exception.
    if (!whole || !control::is_finite(sum_sq_a2) || !(sum_sq_a2 > Scalar{0})) {
      return Scalar{0};
    }
    return sum_sq_a2 / static_cast<Scalar>(2U * tick.count);
  }

 private:
  static constexpr std::uint32_t kMaxCount = 0xFFFFU;

  Scalar last_sum_sq_a2_ = Scalar{0};
  std::uint16_t last_count_ = 0;  // 0: no tick yet
};

}  // namespace identification

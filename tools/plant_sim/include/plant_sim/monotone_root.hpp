// The root of a monotone function on a bracket: the plant's one root finder (the motor's
// fit, its steady points, the load's power for a current).
#pragma once

#include <algorithm>
#include <cmath>

namespace plant_sim {

// The number of evaluations solve_monotone makes at most: beyond it, it gives the middle
// of what is left of the bracket.
inline constexpr int kMonotoneRootMaxEvaluations = 100;

// x in [low, high] with f(x) = target, for f increasing (or, with increasing false,
// decreasing) there. If the bracket holds no root, the end nearer to one: low if f
// already passes the target there, high if it never reaches it.
//
// Regula falsi with the Illinois rule (the end that stays has its value halved), and a
// halving step whenever an estimate lands outside the bracket or two in a row fail to
// halve it. On the plant's smooth curves it meets the bracket's tolerance in about ten
// evaluations where plain bisection takes fifty: the motor's fit nests three of them,
// and cost more than a whole run's plant before.
template <typename F>
double solve_monotone(const F& f, double target, double low, double high, bool increasing) {
  const double sign = increasing ? 1.0 : -1.0;
  double a = low;
  double b = high;
  double fa = sign * (f(a) - target);
  if (!(fa < 0.0)) {
    return a;
  }
  double fb = sign * (f(b) - target);
  if (!(fb > 0.0)) {
    return b;
  }
  int kept = 0;  // > 0: a stayed that many times; < 0: b did
  double width_before = b - a;
  for (int i = 2; i < kMonotoneRootMaxEvaluations; ++i) {
    const double width = b - a;
    if (width <= 1e-14 * std::max(std::abs(a), std::abs(b)) + 1e-300) {
      break;
    }
    double x = b - fb * (width / (fb - fa));
    const bool slow = i % 2 == 0 && width > 0.5 * width_before;
    if (i % 2 == 0) {
      width_before = width;
    }
    if (slow || !(x > a && x < b)) {
      x = a + 0.5 * width;
    }
    const double fx = sign * (f(x) - target);
    if (fx == 0.0) {
      return x;
    }
    if (fx < 0.0) {
      a = x;
      fa = fx;
      kept = kept < 0 ? kept - 1 : -1;
      if (kept <= -2) {
        fb *= 0.5;
      }
    } else {
      b = x;
      fb = fx;
      kept = kept > 0 ? kept + 1 : 1;
      if (kept >= 2) {
        fa *= 0.5;
      }
    }
  }
  return a + 0.5 * (b - a);
}

}  // namespace plant_sim

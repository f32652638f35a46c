// The 5 ms loop's knot watch: what it ignores (the cycles' alternation, the loop's own
// overshoot, a cycle short of a derivative, nonsense) and the ceiling it gives a knot.
#include "control/load_rise_watch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using control::LoadRiseWatch;
using control::RiseWatchInput;

constexpr double kSetpointA = 17.9;
constexpr double kLagS = 0.123;
constexpr double kCycleS = 0.02;
constexpr double kMargin = 0.1;
constexpr double kKj = 0.03;  // A/rpm: 597 rpm at the setpoint

RiseWatchInput<double> cycle(double load_a, double speed_rpm) {
  return {load_a, kCycleS, speed_rpm, kSetpointA, kKj, kLagS, kMargin};
}

TEST(LoadRiseWatch, TheCyclesAlternationAtTheSetpointIsNoKnot) {
  // Consecutive cycles alternate by 0.66 A at the setpoint on paper-fig6's waveform path
  // (their sampling phase): one cycle's derivative would read it as 0.123 / 0.02 x 0.66 =
  // 4 A of rise, over the 1.8 A margin; the pairs cancel it.
  LoadRiseWatch<double> w;
  for (int k = 0; k < 200; ++k) {
    const double alternation = (k % 2 == 0 ? 0.33 : -0.33);
    const double ripple = 0.085 * std::sin(2.0 * 3.14159265 * 9.28 * kCycleS * k);
    EXPECT_EQ(w.step(cycle(kSetpointA + 0.3 + alternation + ripple, kSetpointA / kKj)), 0.0) << k;
  }
}

TEST(LoadRiseWatch, TheLoopsOwnOvershootIsNoKnot) {
  // The speed up from 597 to 700 rpm, K_j as it was: the load heads for 21 A, and rises
  // as fast as the lag lets it, but 700 rpm at K_j explains all of it.
  LoadRiseWatch<double> w;
  double load = kSetpointA;
  for (int k = 0; k < 40; ++k) {
    const double speed = 700.0;
    load += (1.0 - std::exp(-kCycleS / kLagS)) * (kKj * speed - load);
    EXPECT_EQ(w.step(cycle(load, speed)), 0.0) << k;
  }
}

TEST(LoadRiseWatch, AKnotAsksForTheFeedItAllowsOnTheFirstCycleThatShowsIt) {
  LoadRiseWatch<double> w;
  const double speed = kSetpointA / kKj;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(w.step(cycle(kSetpointA, speed)), 0.0);
  }
  // A 1.8x knot: the load heads for 32.2 A through the lag.
  const double a = 1.0 - std::exp(-kCycleS / kLagS);
  const double first = kSetpointA + a * (1.8 * kSetpointA - kSetpointA);
  const double ceiling = w.step(cycle(first, speed));
  ASSERT_GT(ceiling, 0.0);  // the pair's mean is over the setpoint, the rise far over
  const double pair = 0.5 * (first + kSetpointA);
  const double predicted = pair + kLagS * (pair - kSetpointA) / kCycleS;
  EXPECT_NEAR(ceiling, speed * kSetpointA / predicted, 1e-9);
  EXPECT_LT(ceiling, speed);
}

TEST(LoadRiseWatch, ItNeedsThreeCyclesAndStartsAgainOnNonsense) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LoadRiseWatch<double> w;
  // Two cycles give one pair, no derivative: nothing, however high.
  EXPECT_EQ(w.step(cycle(kSetpointA, 597.0)), 0.0);
  EXPECT_EQ(w.step(cycle(40.0, 597.0)), 0.0);
  EXPECT_GT(w.step(cycle(40.0, 597.0)), 0.0);
  for (const auto& bad :
       {cycle(nan, 597.0), cycle(40.0, 0.0),
        RiseWatchInput<double>{40.0, 0.0, 597.0, kSetpointA, kKj, kLagS, kMargin}}) {
    EXPECT_EQ(w.step(bad), 0.0);
    EXPECT_EQ(w.step(cycle(40.0, 597.0)), 0.0);  // the history went with it
    EXPECT_EQ(w.step(cycle(40.0, 597.0)), 0.0);
  }
}

}  // namespace

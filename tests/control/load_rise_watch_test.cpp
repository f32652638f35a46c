// The 5 ms loop's knot watch: what it ignores (the cycles' alternation, the loop's own
// overshoot, a cycle short of a derivative, nonsense), the ceiling it gives a knot, and
// the gain of the wood it reads from each pair of cycles.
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
  return {load_a, kCycleS, speed_rpm, speed_rpm, kSetpointA, kKj, kLagS, kMargin};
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
        RiseWatchInput<double>{40.0, 0.0, 597.0, 597.0, kSetpointA, kKj, kLagS, kMargin},
        RiseWatchInput<double>{40.0, kCycleS, 597.0, 0.0, kSetpointA, kKj, kLagS, kMargin}}) {
    EXPECT_EQ(w.step(bad), 0.0);
    EXPECT_EQ(w.wood_gain_a_per_rpm(), 0.0);
    EXPECT_EQ(w.step(cycle(40.0, 597.0)), 0.0);  // the history went with it
    EXPECT_EQ(w.step(cycle(40.0, 597.0)), 0.0);
  }
}

TEST(LoadRiseWatch, ThePairsGainIsTheWoodsWhileTheCarriageBrakes) {
  // A first-order load at K = 0.054 A/rpm, the carriage braking at 3 rpm per ms (about
  // 3 m/s^2): the load the pair's mean speed settles to, over that speed, is K within
  // the lag of a one-cycle derivative (5 %). Over the speed at the cycle's end it would
  // read more than 10 % high, and more the slower the carriage.
  LoadRiseWatch<double> w;
  EXPECT_EQ(w.wood_gain_a_per_rpm(), 0.0);
  constexpr double kWoodKj = 0.054;
  constexpr double kStepS = 0.0005;
  constexpr int kSteps = 40;  // a 20 ms cycle
  double load = kWoodKj * 600.0;
  double speed = 600.0;
  double last_cycle_rpm = speed;
  for (int k = 0; k < 10; ++k) {
    double load_sum = 0.0;
    double speed_sum = 0.0;
    for (int i = 0; i < kSteps; ++i) {
      speed = k < 2 ? 600.0 : speed - 3000.0 * kStepS;
      load += kStepS / kLagS * (kWoodKj * speed - load);
      load_sum += load;
      speed_sum += speed;
    }
    const double cycle_rpm = speed_sum / kSteps;
    w.step({load_sum / kSteps, kCycleS, speed, cycle_rpm, kSetpointA, kWoodKj, kLagS, kMargin});
    const double pair_rpm = 0.5 * (cycle_rpm + last_cycle_rpm);
    last_cycle_rpm = cycle_rpm;
    if (k >= 2) {
      EXPECT_NEAR(w.wood_gain_a_per_rpm(), kWoodKj, 0.05 * kWoodKj) << k;
    }
    if (k >= 4) {
      EXPECT_GT(w.wood_gain_a_per_rpm() * pair_rpm / speed, 1.1 * kWoodKj) << k;
    }
  }
}

}  // namespace

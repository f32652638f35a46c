// The fast back-off: when it engages, what feed it gives, when it lets go, and in a
// closed loop through a knot, what it saves against the same loop without it.
#include "control/load_back_off.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace {

using control::BackOffInput;
using control::LoadBackOff;

constexpr double kSetpointA = 17.9;
constexpr double kTripA = kSetpointA + 6.0;
constexpr double kLagS = 0.15;
constexpr double kPeriodS = 0.04;
constexpr double kMargin = 0.1;
constexpr double kKj = 0.03;  // A/rpm: 597 rpm at the setpoint

BackOffInput<double> sample(double load_a, double speed_rpm, double kj_before, double kj) {
  return {load_a, kSetpointA, kTripA,  speed_rpm, speed_rpm, kj_before, kj,
          kLagS,  kPeriodS,   kMargin, true,      false,     0.5};
}

TEST(LoadBackOff, AtTheSetpointItNeverEngages) {
  LoadBackOff<double> b;
  for (int k = 0; k < 100; ++k) {
    const double noise = 0.2 * std::sin(1.3 * k);
    EXPECT_FALSE(b.step(sample(kSetpointA + noise, kSetpointA / kKj, kKj, kKj)).engaged);
  }
  EXPECT_EQ(b.episodes(), 0U);
}

TEST(LoadBackOff, TheLoopsOwnOvershootIsNoKnot) {
  // The speed stepped from 597 to 750 rpm: the load heads for 22.5 A, over the trigger,
  // but K_j is what it was, and the rise is what the lag gives (18.5 A after 40 ms).
  LoadBackOff<double> b;
  b.step(sample(kSetpointA, 597.0, kKj, kKj));
  const double speed = 750.0;
  EXPECT_FALSE(b.step(sample(18.5, speed, kKj, kKj)).engaged);
  EXPECT_EQ(b.episodes(), 0U);
}

TEST(LoadBackOff, AKnotBringsTheFeedDownToWhatItAllowsAtOnce) {
  LoadBackOff<double> b;
  const double speed = 597.0;
  b.step(sample(kSetpointA, speed, kKj, kKj));
  // The load rises 3 A in one sample: it settles at 17.9 + 0.15 / 0.04 * 3 + 3 = 32.2 A.
  const auto d = b.step(sample(20.9, speed, kKj, kKj));
  ASSERT_TRUE(d.engaged);
  const double predicted = 20.9 + kLagS / kPeriodS * 3.0;
  EXPECT_NEAR(d.feed_rpm, speed * kSetpointA / predicted, 1e-9);
  EXPECT_TRUE(b.active());
  EXPECT_EQ(b.episodes(), 1U);
}

TEST(LoadBackOff, WhenTheKnotHasPassedTheFeedGoesBackToWhereItWasNotPast) {
  LoadBackOff<double> b;
  const double before = 597.0;
  b.step(sample(kSetpointA, before, kKj, kKj));
  ASSERT_TRUE(b.step(sample(20.9, before, kKj, kKj)).engaged);
  // The estimate has caught the knot: the feed is what it allows, under the start.
  auto d = b.step(sample(24.0, 400.0, kKj, 2.0 * kKj));
  ASSERT_TRUE(d.engaged);
  EXPECT_LE(d.feed_rpm, kSetpointA / (2.0 * kKj) + 1e-9);
  // The knot gone: the estimate is back, so the feed is back at the start, and the
  // episode ends; the load falling fast does not send the feed beyond it.
  d = b.step(sample(19.0, 300.0, 2.0 * kKj, kKj));
  ASSERT_TRUE(d.engaged);
  EXPECT_LE(d.feed_rpm, before);
  EXPECT_NEAR(d.feed_rpm, before, 0.5);  // setpoint / K_j, the feed before the knot
  EXPECT_FALSE(b.active());
  EXPECT_FALSE(b.step(sample(15.0, 500.0, kKj, kKj)).engaged);
}

// An episode through a knot, ended as the knot passes; the feed before it was 597 rpm.
LoadBackOff<double> after_a_knot() {
  LoadBackOff<double> b;
  b.step(sample(kSetpointA, 597.0, kKj, kKj));
  EXPECT_TRUE(b.step(sample(20.9, 597.0, kKj, kKj)).engaged);
  EXPECT_TRUE(b.step(sample(24.0, 400.0, kKj, 2.0 * kKj)).engaged);
  EXPECT_TRUE(b.step(sample(19.0, 300.0, 2.0 * kKj, kKj)).engaged);
  EXPECT_FALSE(b.active());
  return b;
}

// How many samples in a row, from the first after the episode, the PID's feed is held at
// the feed before the knot, with the load at `load_a(k)` and the carriage at `speed_rpm`.
template <typename Load>
int samples_held(LoadBackOff<double>& b, Load load_a, double speed_rpm = 597.0) {
  int held = 0;
  for (int k = 0; k < 40; ++k) {
    const auto d = b.step(sample(load_a(k), speed_rpm, kKj, kKj));
    EXPECT_FALSE(d.engaged);
    if (d.ceiling_rpm > 0.0) {
      EXPECT_EQ(d.ceiling_rpm, 597.0);
      EXPECT_EQ(held, k);  // from the first sample on, without a gap
      ++held;
    }
  }
  return held;
}

TEST(LoadBackOff, AfterAKnotThePidMayNotRunPastTheFeedBeforeIt) {
  // The load dips under the setpoint because it lags the dip of the feed: for 3 T_j
  // (0.45 s, 11 samples) the PID's feed is held at the start's, ...
  auto back = after_a_knot();
  EXPECT_EQ(samples_held(back, [](int k) { return k < 5 ? 12.0 : kSetpointA - 0.5; }), 11);
  // ... and while it is still short of the setpoint band and the carriage has not come
  // back to that feed, up to the cluster's 1 s.
  auto short_of_it = after_a_knot();
  EXPECT_EQ(samples_held(
                short_of_it, [](int) { return 12.0; }, 500.0),
            25);
  // Once the carriage has run at that feed for a lag (here from the first sample), a load
  // still short of the band is softer wood: the cap goes with the 3 T_j.
  auto softer = after_a_knot();
  EXPECT_EQ(samples_held(softer, [](int) { return 12.0; }), 11);
}

TEST(LoadBackOff, WhileTheCarriageBrakesThePredictionAnswersTheSpeedBefore) {
  // Braking from 600 to 400 rpm, the load's rise answers the speed of about a sample
  // back: the feed asked for is the mean of the two samples' speeds scaled, not the
  // present one's (which would take the carriage far below what the knot allows).
  LoadBackOff<double> b;
  b.step(sample(kSetpointA, 600.0, kKj, kKj));
  ASSERT_TRUE(b.step(sample(20.9, 600.0, kKj, kKj)).engaged);
  const auto d = b.step(sample(24.0, 400.0, kKj, kKj));
  ASSERT_TRUE(d.engaged);
  const double predicted = 24.0 + kLagS / kPeriodS * (24.0 - 20.9);
  EXPECT_NEAR(d.feed_rpm, 500.0 * kSetpointA / predicted, 1e-9);
  // With no delay it is the present speed's; a delay beyond a sample is refused.
  for (const double delay : {0.0, 1.5}) {
    LoadBackOff<double> now;
    auto s = sample(kSetpointA, 600.0, kKj, kKj);
    s.speed_delay = delay;
    now.step(s);
    s.load_a = 20.9;
    ASSERT_EQ(now.step(s).engaged, delay <= 1.0);
    s.load_a = 24.0;
    s.speed_rpm = 400.0;
    s.seen_rpm = 400.0;
    const auto e = now.step(s);
    if (delay <= 1.0) {
      EXPECT_NEAR(e.feed_rpm, 400.0 * kSetpointA / predicted, 1e-9);
    } else {
      EXPECT_FALSE(e.engaged);
    }
  }
}

TEST(LoadBackOff, ItScalesTheSpeedAsTheMeasureSeesItAndKeepsTheFeedBeforeAsItWas) {
  // Through the transducer the measure still shows the faster feed: the prediction is
  // scaled by the speed the caller says it answers (seen_speed.hpp), while the feed the
  // episode may come back to is the carriage's own.
  LoadBackOff<double> b;
  auto s = sample(kSetpointA, 600.0, kKj, kKj);
  s.speed_delay = 0.0;
  b.step(s);
  s.load_a = 20.9;
  s.seen_rpm = 650.0;
  const auto d = b.step(s);
  ASSERT_TRUE(d.engaged);
  const double predicted = 20.9 + kLagS / kPeriodS * 3.0;
  EXPECT_NEAR(d.feed_rpm, 650.0 * kSetpointA / predicted, 1e-9);
  // Later the prediction falls under the setpoint, the estimate still rising: the feed
  // is what the estimate allows, never above the carriage's 600 rpm at the start.
  s.load_a = 18.0;
  s.seen_rpm = 500.0;
  s.kj_a_per_rpm = 1.5 * kKj;
  const auto e = b.step(s);
  ASSERT_TRUE(e.engaged);
  EXPECT_NEAR(e.feed_rpm, kSetpointA / (1.5 * kKj), 1e-9);
}

// Through a knot on a measure through the transducer, to where the estimate, on its way
// down from 2 K_j, is still well over the start's: setpoint / K_j would hold the feed at
// 313 rpm, while the load settles at 15 A at a seen 400 rpm, which allows 477.
struct Falling {
  double feed_rpm;
  double by_estimate_rpm;
};
Falling falling_estimate(bool lagging_measure, bool second_in_cluster) {
  LoadBackOff<double> b;
  const auto at = [&](double load_a, double speed_rpm, double kj_before, double kj) {
    auto s = sample(load_a, speed_rpm, kj_before, kj);
    s.lagging_measure = lagging_measure;
    return s;
  };
  b.step(at(kSetpointA, 597.0, kKj, kKj));
  if (second_in_cluster) {
    EXPECT_TRUE(b.step(at(20.9, 597.0, kKj, kKj)).engaged);
    for (int k = 0; k < 2 && b.active(); ++k) {  // settled: the first episode ends
      b.step(at(kSetpointA + 0.1, kSetpointA / kKj, kKj, kKj));
    }
    EXPECT_FALSE(b.active());
    b.step(at(kSetpointA, 597.0, kKj, kKj));
  }
  EXPECT_TRUE(b.step(at(20.9, 597.0, kKj, kKj)).engaged);
  EXPECT_TRUE(b.step(at(24.0, 400.0, kKj, 2.0 * kKj)).engaged);
  auto s = at(15.0, 400.0, 2.0 * kKj, 1.9 * kKj);
  s.speed_delay = 0.0;
  s.load_lag_s = 1e-6;  // the prediction is the load itself
  const auto d = b.step(s);
  EXPECT_TRUE(d.engaged);
  return {d.feed_rpm, kSetpointA / (1.9 * kKj)};
}

TEST(LoadBackOff, ThroughATransducerOnceTheEstimateFallsThePredictionAloneSetsTheFeed) {
  const Falling lagging = falling_estimate(true, false);
  EXPECT_NEAR(lagging.feed_rpm, 400.0 * kSetpointA / 15.0, 0.05);
  EXPECT_GT(lagging.feed_rpm, lagging.by_estimate_rpm + 100.0);
  // Without the transducer's lag the estimate stays the guide, and so it does in the
  // second knot of a cluster: a return there runs into the next.
  for (const Falling& held : {falling_estimate(false, false), falling_estimate(true, true)}) {
    EXPECT_NEAR(held.feed_rpm, held.by_estimate_rpm, 1e-9);
  }
}

TEST(LoadBackOff, OverTheTripsLevelItScalesTheLowerOfTheSeenSpeedAndTheCarriages) {
  // The measure still shows the faster feed (seen 650 rpm, the carriage at 500): under
  // the trip's level the prediction is scaled by the seen speed, over it by the
  // carriage's, which brakes harder while the protection's timer runs.
  for (const double load_a : {22.0, 26.0}) {
    LoadBackOff<double> b;
    auto s = sample(kSetpointA, 600.0, kKj, kKj);
    s.speed_delay = 0.0;
    b.step(s);
    s.load_a = load_a;
    s.speed_rpm = 500.0;
    s.seen_rpm = 650.0;
    const auto d = b.step(s);
    ASSERT_TRUE(d.engaged) << load_a;
    const double predicted = load_a + kLagS / kPeriodS * (load_a - kSetpointA);
    const double scaled = load_a > kTripA ? 500.0 : 650.0;
    EXPECT_NEAR(d.feed_rpm, scaled * kSetpointA / predicted, 1e-9) << load_a;
  }
}

TEST(LoadBackOff, InAHardBandItLetsGoOnceTheLoadHasSettled) {
  LoadBackOff<double> b;
  b.step(sample(kSetpointA, 597.0, kKj, kKj));
  ASSERT_TRUE(b.step(sample(21.0, 597.0, kKj, kKj)).engaged);
  const double hard = 1.6 * kKj;
  // Settled at the setpoint in the hard wood: the PID takes over from the feed it holds.
  EXPECT_TRUE(b.step(sample(kSetpointA + 0.5, kSetpointA / hard, hard, hard)).engaged);
  EXPECT_TRUE(b.step(sample(kSetpointA + 0.4, kSetpointA / hard, hard, hard)).engaged);
  EXPECT_FALSE(b.active());
}

TEST(LoadBackOff, NonsenseNeverEngagesIt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto no_seen_speed = sample(30.0, 597.0, kKj, kKj);
  no_seen_speed.seen_rpm = nan;
  for (const auto& bad :
       {sample(nan, 597.0, kKj, kKj), sample(30.0, 597.0, 0.0, kKj), sample(30.0, 597.0, kKj, -1.0),
        sample(30.0, nan, kKj, kKj), no_seen_speed}) {
    LoadBackOff<double> b;
    b.step(sample(kSetpointA, 597.0, kKj, kKj));
    EXPECT_FALSE(b.step(bad).engaged);
  }
}

// The feed loop through a 1.8x knot of 0.12 s: the carriage follows the feed at 3 m/s^2
// (3060 rpm/s), the load follows K_j n with the lag T_j, an integral controller steps
// the feed every 40 ms, and the K_j estimate is the true gain one sample late. The peak
// load over the setpoint with and without the back-off.
double knot_peak_over_a(bool with_back_off) {
  constexpr double kDt = 0.005;
  constexpr double kRampRpmPerS = 3060.0;
  LoadBackOff<double> b;
  double feed = kSetpointA / kKj;
  double speed = feed;
  double load = kSetpointA;
  double window_load = 0.0;
  double window_speed = 0.0;
  double kj_seen = kKj;
  double peak = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * kDt;
    const double kj = (t >= 0.5 && t < 0.62) ? 1.8 * kKj : kKj;
    speed += std::clamp(feed - speed, -kRampRpmPerS * kDt, kRampRpmPerS * kDt);
    load += kDt / kLagS * (kj * speed - load);
    peak = std::max(peak, load - kSetpointA);
    window_load += load / 8.0;
    window_speed += speed / 8.0;
    if (k % 8 == 7) {
      feed += 4.0 * (kSetpointA - window_load);
      const auto d = b.step(sample(window_load, window_speed, kj_seen, kj));
      if (with_back_off && d.engaged) {
        feed = d.feed_rpm;
      }
      kj_seen = kj;
      window_load = window_speed = 0.0;
    }
  }
  return peak;
}

TEST(LoadBackOff, InAClosedLoopItCutsTheKnotsPeak) {
  const double without = knot_peak_over_a(false);
  const double with = knot_peak_over_a(true);
  EXPECT_GT(without, 3.0);
  EXPECT_LT(with, 0.75 * without) << without;
}

}  // namespace

// The constant-feed comparator: the search over feeds on made-up pass/fail rules, the
// first guess on logs where it can be worked out on paper, and the whole search on the
// bench on a log with a hard knot.
#include "bench/constant_feed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/run.hpp"
#include "plant_sim/scenario.hpp"

namespace {

using bench::FeedSearch;

constexpr double kKappa = 0.001196;  // A/rpm per cm
constexpr bench::RunLimits kLimits{8.0, 0.15, 80.0, 17.9};
constexpr bench::OvercurrentTrip kTrip{6.0, 0.2};

// Drives the search as the bench does: the guess first, then each feed it asks for.
FeedSearch search(double guess, const std::function<bool(double)>& passes,
                  std::vector<double>* tried = nullptr) {
  FeedSearch s(3.0, 80.0, 0.25);
  for (std::optional<double> feed = guess; feed; feed = s.next()) {
    if (tried != nullptr) {
      tried->push_back(*feed);
    }
    s.record(*feed, passes(*feed));
  }
  return s;
}

TEST(FeedSearch, FindsTheLargestPassingFeedToAQuarterFromAGuessEitherSide) {
  const auto passes = [](double f) { return f <= 27.3; };
  for (double guess : {25.0, 27.2, 27.4, 33.0, 60.0, 80.0, 3.0}) {
    std::vector<double> tried;
    const FeedSearch s = search(guess, passes, &tried);
    EXPECT_TRUE(s.found()) << guess;
    EXPECT_TRUE(passes(s.feed())) << guess;
    EXPECT_GT(s.feed(), 27.3 - 0.25) << guess;
    for (double f : tried) {
      EXPECT_GE(f, 3.0);
      EXPECT_LE(f, 80.0);
    }
    EXPECT_EQ(s.trials(), static_cast<int>(tried.size()));
  }
  // A guess within a few m/min costs a handful of runs.
  EXPECT_LE(search(25.0, passes).trials(), 7);
  EXPECT_LE(search(27.2, passes).trials(), 3);
}

TEST(FeedSearch, StopsAtTheFeedLimitWhenEveryFeedPasses) {
  const auto all = [](double) { return true; };
  EXPECT_EQ(search(80.0, all).feed(), 80.0);
  EXPECT_EQ(search(80.0, all).trials(), 1);
  EXPECT_EQ(search(40.0, all).feed(), 80.0);
}

TEST(FeedSearch, SaysSoWhenNoFeedPasses) {
  std::vector<double> tried;
  const FeedSearch s = search(
      20.0, [](double) { return false; }, &tried);
  EXPECT_FALSE(s.found());
  EXPECT_EQ(s.feed(), 3.0);
  EXPECT_EQ(tried.back(), 3.0);  // the run the bench keeps is the one at the lowest feed
}

TEST(KnotTrips, WhenTheCurrentStaysOverTheTripLevelForTheTripTime) {
  constexpr double kTripA = 23.9;
  constexpr double kNoLag = 1e-9;
  // Without the lag: the knot's own duration.
  EXPECT_FALSE(bench::knot_trips(10.0, 30.0, 0.19, kNoLag, kTripA, kTrip));
  EXPECT_TRUE(bench::knot_trips(10.0, 30.0, 0.21, kNoLag, kTripA, kTrip));
  EXPECT_FALSE(bench::knot_trips(10.0, 23.0, 5.0, kNoLag, kTripA, kTrip));  // under it
  // With the saw's 0.15 s: from 10 A toward 40 A the current crosses 23.9 A after
  // 94 ms, peaks at 24.6 A when the 0.1 s knot ends and is back under 6 ms later.
  EXPECT_FALSE(bench::knot_trips(10.0, 40.0, 0.1, 0.15, kTripA, kTrip));
  // From 23.5 A it crosses at once and takes 0.39 s to fall back: a 5 cm knot at
  // 60 m/min trips.
  EXPECT_TRUE(bench::knot_trips(23.5, 47.0, 0.05, 0.15, kTripA, kTrip));
}

// The feed at which the steady current on K_j is at the trip level, setpoint + margin.
double trip_feed(double kj) {
  return 60.0 * bench::kFeedPerRpmMS * (17.9 + 6.0) / kj;
}

TEST(ConstantFeedGuess, IsTheTripFeedOfTheLargestKjOnPlainWood) {
  const plant_sim::LogSpec tapered = {3.0, 25.0, 40.0, 1.0, {}, {}, 1.0, {}, {}, {}};
  EXPECT_NEAR(bench::constant_feed_guess_m_min(tapered, kKappa, kLimits, kTrip, 0.15),
              trip_feed(kKappa * 40.0), 1e-6);
  const plant_sim::LogSpec soft = {3.0, 10.0, 10.0, 0.5, {}, {}, 1.0, {}, {}, {}};
  EXPECT_EQ(bench::constant_feed_guess_m_min(soft, kKappa, kLimits, kTrip, 0.15), 80.0);
}

TEST(ConstantFeedGuess, IsTheLargestFeedAtWhichNoKnotTrips) {
  for (const plant_sim::Knot& knot : {plant_sim::Knot{2.0, 0.3, 2.0}, {2.0, 0.03, 2.0}}) {
    const plant_sim::LogSpec log = {4.0, 30.0, 30.0, 1.0, {}, {knot}, 1.0, {}, {}, {}};
    const double guess = bench::constant_feed_guess_m_min(log, kKappa, kLimits, kTrip, 0.15);
    // The knot in the model at the guess, and 0.1 m/min (the model's step) above it.
    const auto trips = [&](double feed) {
      const double rpm = feed / 60.0 / bench::kFeedPerRpmMS;
      return bench::knot_trips(kKappa * 30.0 * rpm, kKappa * 60.0 * rpm,
                               knot.length_m / (feed / 60.0), 0.15, 23.9, kTrip);
    };
    EXPECT_FALSE(trips(guess)) << knot.length_m;
    EXPECT_TRUE(trips(guess + 0.1)) << knot.length_m;
    EXPECT_LT(guess, trip_feed(kKappa * 30.0)) << knot.length_m;
  }
}

TEST(ConstantFeedController, RunsTheLargestFeedThatTakesAHardBandThrough) {
  // tools/scenarios/hard-band.json: a constant feed takes it through if it is low enough,
  // and in monitor-only mode an overload at the operator's feed holds, then stops.
  const auto load = plant_sim::load_scenario_file(SAW_SOURCE_DIR "/tools/scenarios/hard-band.json");
  ASSERT_TRUE(load.scenario) << load.error;
  const auto chosen = bench::run_scenario(*load.scenario, bench::Controller::constant_feed, false);
  ASSERT_TRUE(chosen.error.empty()) << chosen.error;
  EXPECT_TRUE(chosen.search.found);
  EXPECT_LE(chosen.search.trials, 8);
  const double feed = chosen.constant_feed_m_min;
  EXPECT_TRUE(bench::completed_without_stop(chosen)) << feed;
  ASSERT_LT(feed + 0.5, chosen.limits.max_feed_m_min);
  const auto faster = bench::run_scenario(*load.scenario, bench::Controller::constant_feed, false,
                                          {"SET monitor_feed_m_min " + std::to_string(feed + 0.5)});
  ASSERT_TRUE(faster.error.empty()) << faster.error;
  EXPECT_EQ(faster.search.trials, 0);  // the feed was set: no search
  EXPECT_FALSE(bench::completed_without_stop(faster)) << feed + 0.5;
  EXPECT_NE(std::find(faster.faults.begin(), faster.faults.end(), "overload_at_floor"),
            faster.faults.end());
}

}  // namespace

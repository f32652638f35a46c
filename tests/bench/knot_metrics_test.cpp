// The figures at knots on hand-made logs and traces, where each has a value that can be
// worked out on paper.
#include "bench/knot_metrics.hpp"

#include <gtest/gtest.h>

#include "bench/knot_report.hpp"
#include "bench/metrics.hpp"

namespace {

using bench::KnotEvent;
using bench::Sample;

constexpr double kKappa = 0.001196;  // A/rpm per cm

plant_sim::LogSpec knotted_log(std::vector<plant_sim::Knot> knots) {
  return {3.0, 30.0, 30.0, 1.0, {}, std::move(knots), 1.0, {}, {}, {}};
}

// The blade at 0.5 m/s from x = 0, a sample every millisecond, at `base_a` but over
// [from_s, to_s), where it is `over_a`.
std::vector<Sample> trace_at(double base_a, double over_a, double from_s, double to_s) {
  std::vector<Sample> t;
  for (int i = 0; i <= 6000; ++i) {
    const double time_s = 1e-3 * i;
    const double current_a = time_s >= from_s && time_s < to_s ? over_a : base_a;
    t.push_back({time_s, 0.5 * time_s, current_a, 0.5, 0.0, 0.0});
  }
  return t;
}

bench::RunLimits limits_with_lag(double lag_s) {
  bench::RunLimits l{8.0, 0.15, 80.0, 17.9};
  l.load_lag_s = lag_s;
  return l;
}

TEST(KnotSpans, AnAxialKnotIsItsExtentAndHardness) {
  const plant_sim::LogProfile log(knotted_log({{1.0, 0.1, 2.0}}), kKappa);
  const auto knots = bench::knot_spans(log);
  ASSERT_EQ(knots.size(), 1U);
  EXPECT_NEAR(knots[0].from_m, 1.0, 1.5e-3);
  EXPECT_NEAR(knots[0].to_m, 1.1, 1.5e-3);  // the scan's last millimetre in it
  EXPECT_NEAR(knots[0].excess, 1.0, 1e-9);
}

TEST(KnotSpans, KnotsCloserThanTheMergeAreOneAndFartherAreTwo) {
  const plant_sim::LogProfile close(knotted_log({{1.0, 0.02, 2.0}, {1.04, 0.02, 3.0}}), kKappa);
  const auto one = bench::knot_spans(close);
  ASSERT_EQ(one.size(), 1U);
  EXPECT_NEAR(one[0].excess, 2.0, 1e-9);
  const plant_sim::LogProfile apart(knotted_log({{1.0, 0.02, 2.0}, {1.2, 0.02, 3.0}}), kKappa);
  EXPECT_EQ(bench::knot_spans(apart).size(), 2U);
  const plant_sim::LogProfile faint(knotted_log({{1.0, 0.1, 1.04}}), kKappa);
  EXPECT_TRUE(bench::knot_spans(faint).empty());
}

TEST(JudgeKnots, CountsTheOvercurrentFromArrivalToTheTailOnly) {
  // The knot at [1.0, 1.1] m: the blade is there from 2.0 s to 2.2 s, the tail 3 x 0.1 s.
  std::vector<KnotEvent> knots{{1.0, 1.1, 1.0}};
  const auto limits = limits_with_lag(0.1);
  // 1 A over the limit from 2.1 s to 2.4 s: inside the span and its tail, 0.3 A s.
  bench::judge_knots(trace_at(17.0, 18.9, 2.1, 2.4), 0, 6000, limits, knots);
  EXPECT_TRUE(knots[0].reached);
  EXPECT_NEAR(knots[0].overcurrent_a_s, 0.3, 2e-3);
  EXPECT_NEAR(knots[0].peak_a, 18.9, 1e-12);
  // Over the limit only after the tail has ended (2.5 s on): none of it at the knot.
  std::vector<KnotEvent> late{{1.0, 1.1, 1.0}};
  bench::judge_knots(trace_at(17.0, 18.9, 2.55, 2.9), 0, 6000, limits, late);
  EXPECT_EQ(late[0].overcurrent_a_s, 0.0);
  EXPECT_NEAR(late[0].peak_a, 17.0, 1e-12);
}

TEST(JudgeKnots, ASampleCountsForOneKnotOnly) {
  // Two knots whose tails overlap: the shared second is the first knot's.
  std::vector<KnotEvent> knots{{1.0, 1.05, 1.0}, {1.15, 1.2, 1.0}};
  bench::judge_knots(trace_at(18.9, 18.9, 0.0, 0.0), 0, 6000, limits_with_lag(0.2), knots);
  const double total = knots[0].overcurrent_a_s + knots[1].overcurrent_a_s;
  // From 2.0 s to 2.4 s + 0.6 s: 1.0 A over for 1.0 s, once.
  EXPECT_NEAR(total, 1.0, 3e-3);
}

TEST(JudgeKnots, AKnotPastTheTraceIsNotReachedAndNotCounted) {
  std::vector<KnotEvent> knots{{2.9, 2.95, 1.0}};
  bench::judge_knots(trace_at(18.9, 18.9, 0.0, 0.0), 0, 5000, limits_with_lag(0.1), knots);
  EXPECT_FALSE(knots[0].reached);
  bench::KnotTotals t;
  t.add(knots[0]);
  EXPECT_EQ(t.count, 0U);
  EXPECT_EQ(t.overcurrent_a_s, 0.0);
}

TEST(Remembered, WithinTenCentimetresOfAKnotOfThePassBefore) {
  const std::vector<KnotEvent> before{{1.0, 1.05, 1.0}};
  EXPECT_TRUE(bench::remembered({1.14, 1.2, 1.0}, before));
  EXPECT_TRUE(bench::remembered({0.85, 0.91, 1.0}, before));
  EXPECT_FALSE(bench::remembered({1.16, 1.2, 1.0}, before));
  EXPECT_FALSE(bench::remembered({1.0, 1.05, 1.0}, {}));
}

TEST(Remembered, OnlyKnotsThePassBeforeReachedAreRemembered) {
  bench::Metrics before;
  before.knots = {{1.0, 1.05, 1.0, 20.0, 0.5, false}};
  bench::Metrics pass;
  pass.knots = {{1.02, 1.06, 1.0, 19.0, 0.2, true}};
  EXPECT_EQ(bench::remembered_knots(pass, before).count, 0U);
  before.knots[0].reached = true;
  const bench::KnotTotals t = bench::remembered_knots(pass, before);
  EXPECT_EQ(t.count, 1U);
  EXPECT_NEAR(t.peak_a, 19.0, 1e-12);
  EXPECT_NEAR(t.overcurrent_a_s, 0.2, 1e-12);
}

}  // namespace

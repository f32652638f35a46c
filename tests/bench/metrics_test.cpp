// The figures of merit and the oracle on hand-made logs and traces, where each has a value
// that can be worked out on paper.
#include "bench/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using bench::kFeedPerRpmMS;
using bench::RunLimits;
using bench::Sample;

constexpr double kKappa = 0.001196;  // A/rpm per cm
constexpr RunLimits kLimits{8.0, 0.15, 80.0, 17.9};

plant_sim::LogSpec uniform_log(double length_m, double diameter_cm) {
  return {length_m, diameter_cm, diameter_cm, 1.0, {}, {}, 1.0, {}, {}, {}};
}

TEST(Oracle, UniformLogIsEntryPlusTheFeedThatHoldsTheLimit) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);
  const double v_m_s = kFeedPerRpmMS * 17.9 / (kKappa * 30.0);  // 0.489 m/s
  const double expected = 0.15 / (8.0 / 60.0) + 1.85 / v_m_s;
  EXPECT_NEAR(bench::oracle_cut_time_s(log, kLimits), expected, 1e-9);
}

TEST(Oracle, AKnotCostsItsLengthAtTheLowerFeed) {
  plant_sim::LogSpec spec = uniform_log(2.0, 30.0);
  const plant_sim::LogProfile plain(spec, kKappa);
  spec.knots = {{1.0, 0.1, 2.0}};
  const plant_sim::LogProfile knotted(spec, kKappa);
  const double v_m_s = kFeedPerRpmMS * 17.9 / (kKappa * 30.0);
  // 0.1 m at half the feed takes 0.1 / v longer.
  EXPECT_NEAR(bench::oracle_cut_time_s(knotted, kLimits) - bench::oracle_cut_time_s(plain, kLimits),
              0.1 / v_m_s, 1e-9);
}

TEST(Oracle, TheFeedLimitCapsASoftLog) {
  const plant_sim::LogProfile log(uniform_log(3.0, 10.0), kKappa * 0.1);  // needs > 80 m/min
  EXPECT_NEAR(bench::oracle_cut_time_s(log, kLimits), 0.15 / (8.0 / 60.0) + 2.85 / (80.0 / 60.0),
              1e-9);
}

TEST(Oracle, ATaperedLogIntegratesInClosedForm) {
  // K_j linear in x: the integral of K_j(x) / (K1 I*) dx in closed form.
  const plant_sim::LogProfile log({4.0, 22.0, 35.0, 1.0, {}, {}, 1.0, {}, {}, {}}, kKappa);
  const RunLimits no_entry{8.0, 0.0, 200.0, 17.9};
  const double kj0 = kKappa * 22.0;
  const double kj1 = kKappa * 35.0;
  const double expected = 4.0 * (kj0 + kj1) / 2.0 / (kFeedPerRpmMS * 17.9);
  EXPECT_NEAR(bench::oracle_cut_time_s(log, no_entry), expected, 1e-7);
}

// A 1 3/4 in pitch, 407 mm^2 gullets, 35 m/s, filled to 0.6 at most.
constexpr plant_sim::BladeSpec kBlade{44.5, 407.0, 35.0, 0.6};

TEST(Oracle, TheGulletsCapASoftLogBelowTheMotor) {
  // Hardness 0.5: the motor would allow 2 x 0.489 m/s; the gullets 0.6 x 407 / 300 mm
  // bite, 0.640 m/s.
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa * 0.5);
  RunLimits limits = kLimits;
  limits.blade = kBlade;
  const double gullet_m_s = 0.6 * 407.0 / 300.0 / 44.5 * 35.0;
  EXPECT_NEAR(bench::oracle_speed_m_s(log, limits, 1.0), gullet_m_s, 1e-12);
  EXPECT_NEAR(bench::oracle_cut_time_s(log, limits), 0.15 / (8.0 / 60.0) + 1.85 / gullet_m_s, 1e-9);
  // Without the blade, the motor's.
  EXPECT_NEAR(bench::oracle_speed_m_s(log, kLimits, 1.0), kFeedPerRpmMS * 17.9 / (kKappa * 15.0),
              1e-12);
}

TEST(Oracle, TheGulletsDoNotBindWhereTheMotorIsTheTighter) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);  // 0.489 < 0.640 m/s
  RunLimits limits = kLimits;
  limits.blade = kBlade;
  EXPECT_DOUBLE_EQ(bench::oracle_cut_time_s(log, limits), bench::oracle_cut_time_s(log, kLimits));
}

// A carriage at a steady 0.5 m/s from 0.5 m before the face to 5 cm past the end,
// sampled every millisecond, with the current at the limit but for a 2 A excess over
// [1.0, 1.2) m and an estimate 10 % high.
std::vector<Sample> steady_trace(double length_m, double stop_at_m) {
  std::vector<Sample> trace;
  constexpr double kV = 0.5;
  constexpr double kDt = 1e-3;
  double x = -0.5;
  for (int i = 0; x <= stop_at_m + 0.2; ++i) {
    const double t = i * kDt;
    x = -0.5 + kV * t;
    const bool moving = x < stop_at_m;
    const double shown_x = moving ? x : stop_at_m;
    const bool in_log = shown_x >= 0.0 && shown_x <= length_m;
    const double current = !in_log ? 0.0 : (shown_x >= 1.0 && shown_x < 1.2 ? 19.9 : 17.9);
    trace.push_back(
        {t, shown_x, current, moving ? kV : 0.0, in_log ? 0.03 : 0.0, in_log ? 0.033 : 0.0});
    if (!moving) {
      break;
    }
  }
  return trace;
}

TEST(Metrics, ASteadyCutHasTheFiguresWorkedOutByHand) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);
  const auto m = bench::compute_metrics(steady_trace(2.0, 2.05), log, kLimits);
  ASSERT_TRUE(m.cut_complete);
  EXPECT_NEAR(m.cut_time_s, 4.0, 1e-6);  // 2 m at 0.5 m/s
  EXPECT_NEAR(m.throughput_ratio, bench::oracle_cut_time_s(log, kLimits) / 4.0, 1e-6);
  EXPECT_NEAR(m.mean_feed_m_min, 30.0, 1e-4);
  EXPECT_NEAR(m.current_peak_a, 19.9, 1e-12);
  EXPECT_NEAR(m.overcurrent_a_s, 2.0 * 0.4, 2.0 * 2e-3);  // 2 A for 0.4 s
  // 2 A over 0.2 m of the 1.55 m in [entry + 0.2, L - 0.1].
  EXPECT_NEAR(m.current_rms_error_a, std::sqrt(4.0 * 0.2 / 1.55), 5e-3);
  EXPECT_NEAR(m.kj_rms_rel_error, 0.1, 1e-9);
  EXPECT_NEAR(m.overtravel_m, 0.05, 1e-9);
}

TEST(Metrics, TheGulletsFillAsTheBiteOverTheirArea) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);
  RunLimits limits = kLimits;
  limits.blade = kBlade;
  // 0.5 m/s at 35 m/s over 44.5 mm is a 0.636 mm bite, 190.7 mm^2 of a 300 mm cut: 0.469
  // of the gullet, under its 0.6 all along.
  const auto m = bench::compute_metrics(steady_trace(2.0, 2.05), log, limits);
  EXPECT_NEAR(m.gullet_fill_peak, 0.5 / 35.0 * 44.5 * 300.0 / 407.0, 1e-12);
  EXPECT_EQ(m.gullet_over_m, 0.0);
  // A smaller gullet, 300 mm^2, fills to 0.636 over all 2 m of the cut.
  limits.blade->gullet_area_mm2 = 300.0;
  const auto small = bench::compute_metrics(steady_trace(2.0, 2.05), log, limits);
  EXPECT_NEAR(small.gullet_fill_peak, 0.5 / 35.0 * 44.5, 1e-12);
  EXPECT_NEAR(small.gullet_over_m, 2.0, 1e-3);
  // Without a blade nothing is reported.
  const auto none = bench::compute_metrics(steady_trace(2.0, 2.05), log, kLimits);
  EXPECT_EQ(none.gullet_fill_peak, 0.0);
}

TEST(Metrics, ACutThatStopsShortIsNotComplete) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);
  const auto m = bench::compute_metrics(steady_trace(2.0, 1.5), log, kLimits);
  EXPECT_FALSE(m.cut_complete);
  EXPECT_EQ(m.cut_time_s, 0.0);
  EXPECT_EQ(m.throughput_ratio, 0.0);
  EXPECT_GT(m.oracle_cut_time_s, 0.0);
}

TEST(Metrics, NoSampleInTheLogGivesNothing) {
  const plant_sim::LogProfile log(uniform_log(2.0, 30.0), kKappa);
  const std::vector<Sample> before = {{0.0, -1.0, 0.0, 0.5, 0.0, 0.0},
                                      {1.0, -0.5, 0.0, 0.5, 0.0, 0.0}};
  const auto m = bench::compute_metrics(before, log, kLimits);
  EXPECT_FALSE(m.cut_complete);
  EXPECT_EQ(m.current_peak_a, 0.0);
}

// An opening cut: the air before the wood at the feed limit, the entry where the plane
// meets the wood, then the feed that holds the limit on the chord.
TEST(Oracle, AnOpeningCutCrossesTheAirAtTheFeedLimitAndEntersAtTheWood) {
  plant_sim::LogSpec spec = uniform_log(3.0, 30.0);
  spec.exit_diameter_cm = 42.0;
  spec.setworks = plant_sim::Setworks{18.0, {}, 0.4};
  const plant_sim::LogProfile log(spec, kKappa);
  ASSERT_NEAR(log.wood_from_m(), 1.5, 1e-9);
  EXPECT_NEAR(bench::oracle_speed_m_s(log, kLimits, 1.0), 80.0 / 60.0, 1e-12);
  EXPECT_NEAR(bench::oracle_speed_m_s(log, kLimits, 1.55), 8.0 / 60.0, 1e-12);
  EXPECT_NEAR(bench::oracle_speed_m_s(log, kLimits, 1.7),
              std::min(80.0 / 60.0, kFeedPerRpmMS * 17.9 / log.kj_a_per_rpm(1.7)), 1e-12);
  // Its time: the air at the feed limit, the entry's 0.15 m at the entry speed, the rest
  // at least as long as at the feed limit.
  const double at_least = 1.5 / (80.0 / 60.0) + 0.15 / (8.0 / 60.0) + 1.35 / (80.0 / 60.0);
  EXPECT_GT(bench::oracle_cut_time_s(log, kLimits), at_least);
  EXPECT_LT(bench::oracle_cut_time_s(log, kLimits),
            at_least + 1.35 / (kFeedPerRpmMS * 17.9 / log.kj_a_per_rpm(3.0)));
}

// A log narrower at its exit end, cut outside that end's bark: the board is through where
// the plane leaves the wood, so the oracle's time and the run's cut end there, and the
// air after it counts for neither.
TEST(Oracle, ACutThatEndsInAirEndsWhereTheWoodDoes) {
  plant_sim::LogSpec spec = uniform_log(3.0, 42.0);
  spec.exit_diameter_cm = 30.0;
  spec.setworks = plant_sim::Setworks{18.0, {}, 0.4};
  const plant_sim::LogProfile log(spec, kKappa);
  ASSERT_NEAR(log.wood_to_m(), 1.5, 1e-9);
  ASSERT_EQ(log.wood_from_m(), 0.0);
  // The entry's 0.15 m, then at least as long as at the feed limit, and no longer than
  // at the feed for the tallest chord, over 1.35 m.
  const double entry_s = 0.15 / (8.0 / 60.0);
  const double oracle_s = bench::oracle_cut_time_s(log, kLimits);
  EXPECT_GT(oracle_s, entry_s + 1.35 / (80.0 / 60.0));
  EXPECT_LT(oracle_s, entry_s + 1.35 / (kFeedPerRpmMS * 17.9 / log.kj_a_per_rpm(0.15)));
  // A steady 0.5 m/s from the face through the wood's end, and 0.4 m of air after it.
  const auto m = bench::compute_metrics(steady_trace(3.0, 1.9), log, kLimits);
  ASSERT_TRUE(m.cut_complete);
  EXPECT_NEAR(m.cut_time_s, 3.0, 1e-6);  // 1.5 m at 0.5 m/s
  EXPECT_NEAR(m.mean_feed_m_min, 30.0, 1e-4);
  EXPECT_NEAR(m.throughput_ratio, oracle_s / 3.0, 1e-6);
  EXPECT_NEAR(m.overtravel_m, 0.4, 1e-9);  // past the wood's end
}

}  // namespace

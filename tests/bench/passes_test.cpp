// A whole log cut pass after pass (bench/passes.hpp): each pass runs on its own plane's
// cut, NEXT between them, and the whole log's figures are the passes' taken together.
#include "bench/passes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>

#include "bench/knot_report.hpp"
#include "bench/metrics.hpp"
#include "bench/outputs.hpp"
#include "plant_sim/log_profile.hpp"

namespace {

plant_sim::Scenario scenario(const char* name) {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/" + name + ".json");
  EXPECT_TRUE(load.scenario) << load.error;
  return *load.scenario;
}

TEST(WholeLog, EveryPassIsCutOnItsOwnPlane) {
  const plant_sim::Scenario s = scenario("whorled-log");
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, false);
  ASSERT_EQ(passes.size(), plant_sim::LogProfile::passes(s.log));
  for (std::size_t k = 0; k < passes.size(); ++k) {
    EXPECT_EQ(bench::verdict(passes[k], s), "") << "pass " << k + 1;
    const plant_sim::LogProfile cut(s.log, s.saw.load_coefficient_a_per_rpm_cm, k);
    // The oracle of the pass is that plane's: the plant cut it.
    EXPECT_NEAR(passes[k].metrics.oracle_cut_time_s,
                bench::oracle_cut_time_s(cut, passes[k].limits), 1e-9)
        << "pass " << k + 1;
    EXPECT_TRUE(passes[k].floor_computed);
  }
  EXPECT_EQ(bench::breakdown_verdict(passes, s), "");
  const bench::Breakdown b = bench::breakdown(passes, s);
  EXPECT_TRUE(b.completed);
  double cut_s = 0.0;
  double oracle_s = 0.0;
  double peak_a = 0.0;
  for (const auto& r : passes) {
    cut_s += r.metrics.cut_time_s;
    oracle_s += r.metrics.oracle_cut_time_s;
    peak_a = std::max(peak_a, r.metrics.current_peak_a);
  }
  EXPECT_DOUBLE_EQ(b.cut_time_s, cut_s);
  EXPECT_DOUBLE_EQ(b.throughput_ratio, oracle_s / cut_s);
  EXPECT_DOUBLE_EQ(b.current_peak_a, peak_a);
  EXPECT_GT(b.throughput_ratio, 0.9);
  // The merged run's knots are every pass's.
  std::size_t knots = 0;
  double knot_overcurrent = 0.0;
  for (const auto& r : passes) {
    knots += r.metrics.knot_totals.count;
    knot_overcurrent += r.metrics.knot_totals.overcurrent_a_s;
  }
  const bench::RunResult merged = bench::merged_run(passes, s);
  EXPECT_EQ(merged.metrics.knot_totals.count, knots);
  EXPECT_GT(knots, 0U);
  EXPECT_NEAR(merged.metrics.knot_totals.overcurrent_a_s, knot_overcurrent, 1e-12);
}

// From the second pass on, a run that keeps its trace has the preview floor with every
// plan (preview_floor.hpp), and the whole log's later passes take them together: a
// remembered knot braked for in full over its window costs the floor knots' overcurrent,
// and time.
TEST(WholeLog, LaterPassesHaveThePreviewFloor) {
  const plant_sim::Scenario s = scenario("whorled-log");
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, true);
  ASSERT_GT(passes.size(), 2U);
  EXPECT_TRUE(passes[0].preview_floors.empty());
  for (std::size_t k = 1; k < passes.size(); ++k) {
    EXPECT_EQ(passes[k].preview_floors.size(), std::size(bench::kPreviewPlans)) << k;
  }
  const bench::LaterPasses later = bench::later_passes(passes);
  ASSERT_EQ(later.preview_floors.size(), std::size(bench::kPreviewPlans));
  const bench::PreviewFloorTotals& robust = later.preview_floors.back();
  ASSERT_EQ(robust.plan.window_m, 0.13);
  ASSERT_EQ(robust.plan.depth_share, 1.0);
  EXPECT_EQ(robust.remembered.count, later.floor_remembered.count);
  EXPECT_LT(robust.remembered.overcurrent_a_s, 0.1 * later.floor_remembered.overcurrent_a_s);
  EXPECT_LT(robust.remembered.peak_a, later.floor_remembered.peak_a);
  EXPECT_LT(robust.throughput_ratio, later.throughput_ratio);
  const nlohmann::json j = bench::later_passes_json(later);
  ASSERT_EQ(j["preview_floors"].size(), std::size(bench::kPreviewPlans));
  EXPECT_EQ(j["preview_floors"][0]["window_cm"], 0.0);
  EXPECT_EQ(j["preview_floors"].back()["depth_share"], 1.0);
}

// A single-pass scenario is a breakdown of one pass: the same run as run_scenario's.
TEST(WholeLog, ASinglePassScenarioIsOnePass) {
  const plant_sim::Scenario s = scenario("paper-fig6");
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, false);
  ASSERT_EQ(passes.size(), 1U);
  const bench::RunResult one = bench::run_scenario(s, bench::Controller::self_tuning, false);
  EXPECT_DOUBLE_EQ(passes[0].metrics.throughput_ratio, one.metrics.throughput_ratio);
  EXPECT_DOUBLE_EQ(passes[0].metrics.overcurrent_a_s, one.metrics.overcurrent_a_s);
  EXPECT_TRUE(bench::breakdown(passes, s).completed);
}

// A breakdown that stops short says which pass and how many were cut.
TEST(WholeLog, ABreakdownCutShortFails) {
  const plant_sim::Scenario s = scenario("whorled-log");
  std::vector<bench::RunResult> passes(2);
  for (auto& r : passes) {
    r.returned = true;
    r.metrics.cut_complete = true;
  }
  EXPECT_FALSE(bench::breakdown(passes, s).completed);
  EXPECT_NE(bench::breakdown_verdict(passes, s).find("only 2 of 6 passes"), std::string::npos);
  passes[1].returned = false;
  EXPECT_EQ(bench::breakdown_verdict(passes, s).rfind("pass 2: ", 0), 0U);
}

// A tapered log's opening cuts (opening-cuts.json): the first and last planes lie
// outside the entry end's bark. The firmware, given the scan, crosses the air faster than
// the entry feed, meets the wood at the entry feed, and every pass comes back without a
// fault; the passes through the face are not slowed by them.
TEST(WholeLog, AnOpeningCutCrossesTheAirAndEntersAtTheWood) {
  const plant_sim::Scenario s = scenario("opening-cuts");
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, true);
  ASSERT_EQ(passes.size(), 7U);
  EXPECT_EQ(bench::breakdown_verdict(passes, s), "");
  for (const std::size_t k : {std::size_t{0}, std::size_t{6}}) {
    const plant_sim::LogProfile cut(s.log, s.saw.load_coefficient_a_per_rpm_cm, k);
    const double wood_m = cut.wood_from_m();
    ASSERT_GT(wood_m, 0.5) << "pass " << k + 1;
    double air_top = 0.0;
    double at_wood = -1.0;
    for (const auto& row : passes[k].trace) {
      if (row.true_x_m > 0.2 && row.true_x_m < wood_m - 0.4) {
        air_top = std::max(air_top, row.true_feed_m_min);
      }
      if (at_wood < 0.0 && row.true_x_m >= wood_m) {
        at_wood = row.true_feed_m_min;
      }
    }
    EXPECT_GT(air_top, 4.0 * passes[k].limits.entry_speed_m_min) << "pass " << k + 1;
    EXPECT_LE(at_wood, passes[k].limits.entry_speed_m_min * 1.02) << "pass " << k + 1;
    EXPECT_TRUE(passes[k].faults.empty()) << "pass " << k + 1;
  }
  for (std::size_t k = 1; k + 1 < passes.size(); ++k) {
    EXPECT_GT(passes[k].metrics.throughput_ratio, 0.97) << "pass " << k + 1;
  }
}

// The same log loaded large end first (butt-first.json): the first and last planes lie
// outside the exit end's bark and leave the wood before it. The firmware, given the scan,
// ends those boards where the current falls, without a tail-sensor fault, and stands
// still before where a full pass would; the passes through the exit end are as before.
TEST(WholeLog, ACutThatEndsInAirEndsWhereTheWoodDoes) {
  const plant_sim::Scenario s = scenario("butt-first");
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, true);
  ASSERT_EQ(passes.size(), 7U);
  EXPECT_EQ(bench::breakdown_verdict(passes, s), "");
  for (const std::size_t k : {std::size_t{0}, std::size_t{6}}) {
    const plant_sim::LogProfile cut(s.log, s.saw.load_coefficient_a_per_rpm_cm, k);
    ASSERT_LT(cut.wood_to_m(), cut.length_m() - 0.5) << "pass " << k + 1;
    double furthest_m = 0.0;
    for (const auto& row : passes[k].trace) {
      furthest_m = std::max(furthest_m, row.true_x_m);
    }
    EXPECT_GT(furthest_m, cut.wood_to_m()) << "pass " << k + 1;
    EXPECT_LT(furthest_m, cut.length_m() + 0.05) << "pass " << k + 1;
    EXPECT_TRUE(passes[k].faults.empty()) << "pass " << k + 1;
    EXPECT_TRUE(passes[k].metrics.cut_complete) << "pass " << k + 1;
    EXPECT_GT(passes[k].metrics.throughput_ratio, 0.9) << "pass " << k + 1;
  }
  for (std::size_t k = 1; k + 1 < passes.size(); ++k) {
    EXPECT_GT(passes[k].metrics.throughput_ratio, 0.96) << "pass " << k + 1;
  }
}

}  // namespace

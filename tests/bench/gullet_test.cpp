// The gullet limit closed around the plant: the small softwood log cut pass after pass
// with the blade's parameters, the scanned log and each pass's plane, against the same
// breakdown with the limit switched off (docs/bench.md, "The gullet limit").
#include <gtest/gtest.h>

#include <string>

#include "bench/passes.hpp"
#include "bench/run.hpp"
#include "plant_sim/log_scan.hpp"

namespace {

plant_sim::Scenario small_spruce() {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/small-spruce.json");
  EXPECT_TRUE(load.scenario) << load.error;
  return *load.scenario;
}

TEST(GulletLimit, NoPassRunsAboveIt) {
  const plant_sim::Scenario s = small_spruce();
  const auto passes = bench::run_passes(s, bench::Controller::self_tuning, false);
  ASSERT_EQ(passes.size(), 4U);
  EXPECT_EQ(bench::breakdown_verdict(passes, s), "");
  for (std::size_t k = 0; k < passes.size(); ++k) {
    const bench::Metrics& m = passes[k].metrics;
    EXPECT_EQ(m.gullet_over_m, 0.0) << "pass " << k + 1;
    EXPECT_LE(m.gullet_fill_peak, 0.6) << "pass " << k + 1;
    // And it uses them: the bound is the gullet's on the largest log within the scanner's
    // 5 mm, not a timid one.
    EXPECT_GT(m.gullet_fill_peak, 0.56) << "pass " << k + 1;
    // The floor holds the same limit, so it is a bound the firmware stays under.
    EXPECT_LT(m.throughput_ratio, passes[k].floor.throughput_ratio) << "pass " << k + 1;
  }
}

TEST(GulletLimit, SwitchedOffTheFeedSpillsTheGullets) {
  const plant_sim::Scenario s = small_spruce();
  const auto passes =
      bench::run_passes(s, bench::Controller::self_tuning, false, {"SET gullet_fill 0"});
  ASSERT_EQ(passes.size(), 4U);
  const bench::Breakdown b = bench::breakdown(passes, s);
  // The motor's limit lets the feed run to half as full again as the gullets carry, over
  // most of every pass.
  EXPECT_GT(b.gullet_fill_peak, 0.8);
  EXPECT_GT(b.gullet_over_m, 5.0);
  EXPECT_GT(b.throughput_ratio, 1.0);  // faster than the oracle that keeps the gullets
}

// A scanner of 1 cm, this log read 0.8 cm under its exit end (the draw of seed 6): on
// the scan alone the gullets overfill; taken at the scanner's accuracy they do not.
TEST(GulletLimit, TheScannersAccuracyKeepsAnUnderReadLogsGullets) {
  plant_sim::Scenario s = small_spruce();
  s.sensors.scan_accuracy_cm = 1.0;
  s.sensors.seed = 6;
  ASSERT_LT(plant_sim::scan_log(s.log, s.sensors).exit_diameter_cm, s.log.exit_diameter_cm - 0.5);
  const auto on_scan =
      bench::run_passes(s, bench::Controller::self_tuning, false, {"SET scan_tolerance_cm 0"});
  const auto at_accuracy = bench::run_passes(s, bench::Controller::self_tuning, false);
  ASSERT_EQ(on_scan.size(), 4U);
  ASSERT_EQ(at_accuracy.size(), 4U);
  EXPECT_GT(bench::breakdown(on_scan, s).gullet_over_m, 0.5);
  EXPECT_GT(bench::breakdown(on_scan, s).gullet_fill_peak, 0.6);
  EXPECT_EQ(bench::breakdown(at_accuracy, s).gullet_over_m, 0.0);
  EXPECT_LE(bench::breakdown(at_accuracy, s).gullet_fill_peak, 0.6);
}

}  // namespace

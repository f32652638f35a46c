// The gullet limit closed around the plant: the small softwood log cut pass after pass
// with the blade's parameters, the scanned log and each pass's plane, against the same
// breakdown with the limit switched off (docs/bench.md, "The gullet limit").
#include <gtest/gtest.h>

#include <string>

#include "bench/passes.hpp"
#include "bench/run.hpp"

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
    // And it uses them: the bound is the gullet's, not a timid one.
    EXPECT_GT(m.gullet_fill_peak, 0.57) << "pass " << k + 1;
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

}  // namespace

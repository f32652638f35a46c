// A population's whole logs (bench/whole_log_draw.hpp): drawn within the loader's ranges,
// the same log as without them in all but the cut, and cut through every pass.
#include "bench/whole_log_draw.hpp"

#include <gtest/gtest.h>

#include "bench/outputs.hpp"
#include "bench/passes.hpp"
#include "bench/population.hpp"
#include "paper_scenario.hpp"
#include "plant_sim/log_profile.hpp"

namespace {

bench::PopulationRanges whole() {
  bench::PopulationRanges r;
  r.whole_logs = true;
  return r;
}

// Each draw reads back through the scenario loader, so its keys are in range; its planes
// run from near the bark at the narrower end, or for some logs the wider, towards the far
// side, so that some passes meet or leave the wood partway along.
TEST(WholeLogDraw, EveryLogLoadsWithItsPasses) {
  const auto saw = saw::test::paper_scenario();
  bool frozen = false;
  bool rotten = false;
  int partial = 0;
  for (int i = 0; i < 300; ++i) {
    const plant_sim::Scenario s = bench::random_log(3, i, saw, whole());
    const auto back = plant_sim::parse_scenario(bench::scenario_json(s).dump());
    ASSERT_TRUE(back.scenario) << s.name << ": " << back.error;
    const plant_sim::LogSpec& log = back.scenario->log;
    EXPECT_TRUE(log.knots.empty()) << "the whorls' branches are its knots";
    EXPECT_FALSE(log.whorls.empty());
    ASSERT_TRUE(log.setworks);
    const std::size_t passes = plant_sim::LogProfile::passes(log);
    EXPECT_GE(passes, 2U) << s.name;
    EXPECT_LE(passes, 10U) << s.name;
    const double half_cm = 0.5 * std::min(log.entry_diameter_cm, log.exit_diameter_cm);
    EXPECT_GE(log.setworks->first_offset_cm, half_cm - 4.0);
    partial += log.setworks->first_offset_cm >= half_cm ? 1 : 0;
    frozen = frozen || log.radial_hardness.back().factor > 1.2;
    rotten = rotten || log.radial_hardness.front().factor < 0.8;
  }
  EXPECT_TRUE(frozen) << "some logs have a frozen shell";
  EXPECT_TRUE(rotten) << "some logs have heart rot";
  EXPECT_GT(partial, 20) << "some logs' first pass meets or leaves the wood partway along";
  EXPECT_LT(partial, 100) << "most are opened inside the narrower end's bark";
}

// The branches rise towards the top, the small end, whichever face enters first.
TEST(WholeLogDraw, BranchesRiseTowardsTheSmallEnd) {
  const auto saw = saw::test::paper_scenario();
  for (int i = 0; i < 100; ++i) {
    const plant_sim::LogSpec log = bench::random_log(5, i, saw, whole()).log;
    if (log.entry_diameter_cm == log.exit_diameter_cm) {
      continue;
    }
    const double towards_exit = log.exit_diameter_cm < log.entry_diameter_cm ? 1.0 : -1.0;
    for (const auto& w : log.whorls) {
      for (const auto& b : w.branches) {
        EXPECT_GT(b.rise_deg * towards_exit, 0.0) << i;
      }
    }
  }
}

// From a stream of its own: the log is the same in all else, knots aside.
TEST(WholeLogDraw, LeavesTheRestOfTheLogAsItWas) {
  const auto saw = saw::test::paper_scenario();
  for (int i = 0; i < 50; ++i) {
    const auto plain = bench::random_log(9, i, saw);
    const auto cut = bench::random_log(9, i, saw, whole());
    EXPECT_EQ(plain.log.length_m, cut.log.length_m);
    EXPECT_EQ(plain.log.entry_diameter_cm, cut.log.entry_diameter_cm);
    EXPECT_EQ(plain.log.hardness, cut.log.hardness);
    EXPECT_EQ(plain.log.hardness_profile.size(), cut.log.hardness_profile.size());
    EXPECT_EQ(plain.sensors.seed, cut.sensors.seed);
    EXPECT_TRUE(plain.log.single_pass_law());
  }
}

// A population of whole logs: each run is its breakdown, merged.
TEST(WholeLogPopulation, EachRunIsTheWholeBreakdown) {
  const auto saw = saw::test::paper_scenario();
  const bench::PopulationResult p = bench::run_population(4, 1, {bench::Controller::self_tuning}, 2,
                                                          saw, {}, bench::Spread::none, whole());
  ASSERT_EQ(p.runs.size(), 4U);
  EXPECT_TRUE(p.whole_logs);
  EXPECT_TRUE(bench::population_json(p, 1)["whole_logs"].get<bool>());
  for (const auto& run : p.runs) {
    const plant_sim::Scenario& s = p.logs[static_cast<std::size_t>(run.log_index)];
    EXPECT_EQ(run.failure, "") << s.name;
    const auto passes = bench::run_passes(s, bench::Controller::self_tuning, false);
    const bench::Breakdown b = bench::breakdown(passes, s);
    EXPECT_DOUBLE_EQ(run.result.metrics.throughput_ratio, b.throughput_ratio) << s.name;
    EXPECT_DOUBLE_EQ(run.result.metrics.overcurrent_a_s, b.overcurrent_a_s) << s.name;
    EXPECT_DOUBLE_EQ(run.result.floor.current_peak_a, b.floor_peak_a) << s.name;
    EXPECT_TRUE(run.result.returned);
  }
}

// A breakdown cut short is neither complete nor returned as one run.
TEST(WholeLogPopulation, AMergedRunCutShortFails) {
  const plant_sim::Scenario s = bench::random_log(1, 0, saw::test::paper_scenario(), whole());
  bench::RunResult pass;
  pass.returned = true;
  pass.metrics.cut_complete = true;
  pass.metrics.cut_time_s = 10.0;
  pass.metrics.oracle_cut_time_s = 9.0;
  pass.metrics.current_rms_error_a = 0.5;
  const bench::RunResult one = bench::merged_run({pass}, s);
  EXPECT_FALSE(one.returned);
  EXPECT_FALSE(one.metrics.cut_complete);
  EXPECT_NE(bench::verdict(one, s), "");
  EXPECT_DOUBLE_EQ(one.metrics.throughput_ratio, 0.9);
  EXPECT_DOUBLE_EQ(one.metrics.current_rms_error_a, 0.5);
}

}  // namespace

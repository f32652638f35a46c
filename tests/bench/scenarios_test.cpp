// Every named scenario in tools/scenarios, cut by self-tuning: it completes without a
// stopping fault but the ones the scenario declares, and its causal floor is there to
// judge it by (docs/bench.md gives the figures).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/outputs.hpp"
#include "bench/run.hpp"
#include "plant_sim/scenario.hpp"

namespace {

std::vector<std::string> named_scenarios() {
  std::vector<std::string> paths;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(SAW_SOURCE_DIR) + "/tools/scenarios")) {
    if (entry.path().extension() == ".json") {
      paths.push_back(entry.path().string());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(NamedScenarios, TheKindsOfLogMillsSeeAreAllThere) {
  const auto paths = named_scenarios();
  for (const char* kind : {"paper-fig6", "hard-knot", "hard-band", "soft-stretch", "frozen-band",
                           "butt-swell", "knot-cluster", "soft-to-hard"}) {
    EXPECT_TRUE(std::any_of(paths.begin(), paths.end(), [&](const std::string& p) {
      return std::filesystem::path(p).stem() == kind;
    })) << kind;
  }
}

TEST(NamedScenarios, SelfTuningCutsEachWithoutAnUndeclaredStop) {
  for (const std::string& path : named_scenarios()) {
    const auto load = plant_sim::load_scenario_file(path);
    ASSERT_TRUE(load.scenario) << path << ": " << load.error;
    const bench::RunResult r = bench::run_scenario(*load.scenario, bench::Controller::self_tuning);
    EXPECT_TRUE(r.error.empty()) << path << ": " << r.error;
    EXPECT_EQ(bench::verdict(r, *load.scenario), "") << path;
    ASSERT_TRUE(r.floor_computed) << path;
    EXPECT_GT(r.floor.throughput_ratio, 0.9) << path;
  }
}

}  // namespace

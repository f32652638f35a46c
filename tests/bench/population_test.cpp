// The random logs of a population and the statistics over them.
#include "bench/population.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "plant_sim/scenario.hpp"

#include "paper_scenario.hpp"

namespace {

TEST(RandomLog, IsAPureFunctionOfSeedAndIndex) {
  const auto saw = saw::test::paper_scenario();
  const auto a = bench::random_log(7, 12, saw);
  const auto b = bench::random_log(7, 12, saw);
  EXPECT_EQ(a.log.length_m, b.log.length_m);
  EXPECT_EQ(a.log.entry_diameter_cm, b.log.entry_diameter_cm);
  EXPECT_EQ(a.log.knots.size(), b.log.knots.size());
  EXPECT_EQ(a.sensors.seed, b.sensors.seed);
  EXPECT_NE(bench::random_log(7, 13, saw).log.length_m, a.log.length_m);
  EXPECT_NE(bench::random_log(8, 12, saw).log.length_m, a.log.length_m);
}

// The scattered knots and the rest; log_features_test has the profiles and whorls.
TEST(RandomLog, StaysInTheIssuesRangesAndCoversThem) {
  const auto saw = saw::test::paper_scenario();
  bench::PopulationRanges r;
  r.features = false;
  bool small_first = false;
  bool large_first = false;
  bool no_knots = false;
  bool four_knots = false;
  double lowest_hardness = 10.0;
  double highest_hardness = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const auto s = bench::random_log(1, i, saw, r);
    const auto& log = s.log;
    ASSERT_GE(log.length_m, r.length_m[0]);
    ASSERT_LE(log.length_m, r.length_m[1]);
    const double small = std::min(log.entry_diameter_cm, log.exit_diameter_cm);
    const double taper_per_4m =
        std::abs(log.exit_diameter_cm - log.entry_diameter_cm) * 4.0 / log.length_m;
    ASSERT_GE(small, r.diameter_cm[0]);
    ASSERT_LE(small, r.diameter_cm[1]);
    ASSERT_LE(taper_per_4m, r.taper_cm_per_4m[1] + 1e-9);
    small_first = small_first || log.entry_diameter_cm < log.exit_diameter_cm;
    large_first = large_first || log.entry_diameter_cm > log.exit_diameter_cm;
    ASSERT_GE(log.hardness, r.hardness[0]);
    ASSERT_LE(log.hardness, r.hardness[1]);
    lowest_hardness = std::min(lowest_hardness, log.hardness);
    highest_hardness = std::max(highest_hardness, log.hardness);
    ASSERT_LE(log.knots.size(), 4U);
    no_knots = no_knots || log.knots.empty();
    four_knots = four_knots || log.knots.size() == 4U;
    for (std::size_t k = 0; k < log.knots.size(); ++k) {
      const auto& knot = log.knots[k];
      ASSERT_GE(knot.hardness, r.knot_factor[0]);
      ASSERT_LE(knot.hardness, r.knot_factor[1]);
      ASSERT_GE(knot.length_m, r.knot_length_m[0]);
      ASSERT_LE(knot.length_m, r.knot_length_m[1]);
      ASSERT_GE(knot.at_m, 0.0);
      ASSERT_LE(knot.at_m + knot.length_m, log.length_m);
      if (k > 0) {  // sorted, and no two overlap (their factors would multiply)
        ASSERT_GE(knot.at_m, log.knots[k - 1].at_m + log.knots[k - 1].length_m);
      }
    }
    ASSERT_GE(s.sensors.current_noise_a, r.noise_a[0]);
    ASSERT_LE(s.sensors.current_noise_a, r.noise_a[1]);
    ASSERT_EQ(s.saw.current_limit_a, saw.saw.current_limit_a);
  }
  EXPECT_TRUE(small_first && large_first);
  EXPECT_TRUE(no_knots && four_knots);
  EXPECT_LT(lowest_hardness, 0.62);
  EXPECT_GT(highest_hardness, 1.78);
}

TEST(Distribution, PercentilesInterpolateAndWorstFollowsTheSense) {
  std::vector<double> values;
  for (int i = 101; i >= 1; --i) {  // unsorted on purpose
    values.push_back(i);
  }
  const auto lower_better = bench::distribution(values, false);
  EXPECT_DOUBLE_EQ(lower_better.mean, 51.0);
  EXPECT_DOUBLE_EQ(lower_better.p5, 6.0);
  EXPECT_DOUBLE_EQ(lower_better.p50, 51.0);
  EXPECT_DOUBLE_EQ(lower_better.p95, 96.0);
  EXPECT_DOUBLE_EQ(lower_better.worst, 101.0);
  EXPECT_DOUBLE_EQ(bench::distribution(values, true).worst, 1.0);
  EXPECT_DOUBLE_EQ(bench::distribution({1.0, 2.0}, false).p50, 1.5);
}

TEST(Population, RunsEveryLogThroughEveryControllerTheSameOnAnyThreadCount) {
  const auto saw = saw::test::paper_scenario();
  const std::vector<bench::Controller> both = {bench::Controller::self_tuning,
                                               bench::Controller::fixed_pid};
  const auto one = bench::run_population(4, 3, both, 1, saw);
  const auto two = bench::run_population(4, 3, both, 2, saw);
  ASSERT_EQ(one.runs.size(), 8U);
  ASSERT_EQ(two.runs.size(), 8U);
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_EQ(one.runs[i].log_index, static_cast<int>(i / 2));
    EXPECT_EQ(one.runs[i].controller, both[i % 2]);
    EXPECT_TRUE(one.runs[i].result.error.empty()) << one.runs[i].result.error;
    EXPECT_TRUE(one.runs[i].result.trace.empty());  // populations keep no traces
    // Deterministic: the same figures whichever thread ran it.
    EXPECT_EQ(one.runs[i].result.metrics.cut_time_s, two.runs[i].result.metrics.cut_time_s);
    EXPECT_EQ(one.runs[i].result.metrics.current_rms_error_a,
              two.runs[i].result.metrics.current_rms_error_a);
    // Every run has its log's causal floor, and a log's is the same for both controllers:
    // it depends on the log, the machine and the limits, not on who cuts.
    ASSERT_TRUE(one.runs[i].result.floor_computed);
    EXPECT_TRUE(one.runs[i].result.late_floors.empty());  // those come with a trace
    const bench::Metrics& floor = one.runs[i].result.floor;
    const bench::Metrics& first = one.runs[i - i % 2].result.floor;
    EXPECT_EQ(floor.overcurrent_a_s, first.overcurrent_a_s);
    EXPECT_EQ(floor.current_peak_a, first.current_peak_a);
    EXPECT_GT(floor.throughput_ratio, 0.9);
    // It may pass the oracle by a little: through the load's lag it runs over the limit
    // for a moment where the oracle holds to it.
    EXPECT_LT(floor.throughput_ratio, 1.01);
  }
  const auto j = bench::population_json(two, 3);
  EXPECT_EQ(j["logs"], 4);
  for (const char* c : {"self-tuning", "fixed-pid"}) {
    const auto& m = j["controllers"][c]["metrics"];
    for (const char* metric : {"throughput_ratio", "current_rms_error_a", "overcurrent_a_s",
                               "kj_rms_rel_error", "current_peak_a"}) {
      for (const char* stat : {"mean", "p5", "p50", "p95", "worst"}) {
        EXPECT_TRUE(m[metric][stat].is_number()) << c << " " << metric << " " << stat;
      }
    }
    const auto& f = j["controllers"][c]["floor"];
    for (const char* metric :
         {"floor_throughput_ratio", "floor_peak_a", "floor_overcurrent_a_s", "floor_rms_error_a"}) {
      EXPECT_TRUE(f[metric]["mean"].is_number()) << c << " " << metric;
      EXPECT_TRUE(f[metric]["p95"].is_number()) << c << " " << metric;
    }
  }
  std::ostringstream csv;
  bench::write_population_csv(two, csv);
  const std::string header = csv.str().substr(0, csv.str().find('\n'));
  EXPECT_NE(header.find(",floor_throughput_ratio,floor_peak_a,floor_overcurrent_a_s,"
                        "floor_rms_error_a,"),
            std::string::npos)
      << header;
  // The fixed PID trips on two of these four knotty logs on the induction motor; the
  // adaptive loop cuts them all.
  EXPECT_GT(j["controllers"]["self-tuning"]["metrics"]["throughput_ratio"]["mean"].get<double>(),
            0.95);
  EXPECT_GT(j["speed_x"].get<double>(), 0.0);
}

}  // namespace

namespace {

// The issue's comparison on a smaller sample (docs/bench.md has the 1000-log figures):
// adapting K_j wins on the worst logs' throughput, and on the overcurrent tail by far;
// fixed-pid's mean throughput, a little higher with the braking feed-forward (0.991
// against 0.989 on these 100), comes of running over the limit. On logs with scattered
// knots only, self-tuning cuts every one.
TEST(Population, SelfTuningBeatsTheFixedPidOnRandomLogs) {
  const auto saw = saw::test::paper_scenario();
  bench::PopulationRanges knots_only;
  knots_only.features = false;
  const auto p =
      bench::run_population(100, 1, {bench::Controller::self_tuning, bench::Controller::fixed_pid},
                            2, saw, {}, bench::Spread::none, knots_only);
  const auto j = bench::population_json(p, 1);
  EXPECT_EQ(j["log_kinds"], "knots");
  const auto& self = j["controllers"]["self-tuning"];
  const auto& fixed = j["controllers"]["fixed-pid"];
  EXPECT_GT(self["metrics"]["throughput_ratio"]["p5"].get<double>(),
            fixed["metrics"]["throughput_ratio"]["p5"].get<double>());
  EXPECT_LT(self["metrics"]["current_rms_error_a"]["mean"].get<double>(),
            fixed["metrics"]["current_rms_error_a"]["mean"].get<double>());
  EXPECT_LE(self["metrics"]["overcurrent_a_s"]["p95"].get<double>(),
            fixed["metrics"]["overcurrent_a_s"]["p95"].get<double>());
  EXPECT_EQ(self["failures"].size(), 0U) << self["failures"].dump();
  EXPECT_GT(self["metrics"]["throughput_ratio"]["p5"].get<double>(), 0.95);
}

// On the logs as mills see them (soft stretches, hard bands, whorls) self-tuning leads on
// the overcurrent and the peak by far, and on the worst logs' throughput. fixed-pid's mean
// throughput is a little higher (0.991 against 0.988 on these 100) only by running over
// the limit: 2.6 times the mean overcurrent (docs/bench.md).
TEST(Population, SelfTuningLeadsOnLogsWithHardnessProfiles) {
  const auto saw = saw::test::paper_scenario();
  const auto p = bench::run_population(
      100, 1, {bench::Controller::self_tuning, bench::Controller::fixed_pid}, 2, saw);
  const auto j = bench::population_json(p, 1);
  EXPECT_EQ(j["log_kinds"], "mill");
  const auto& self = j["controllers"]["self-tuning"];
  const auto& fixed = j["controllers"]["fixed-pid"];
  EXPECT_GT(self["metrics"]["throughput_ratio"]["p5"].get<double>(),
            fixed["metrics"]["throughput_ratio"]["p5"].get<double>());
  EXPECT_LT(self["metrics"]["overcurrent_a_s"]["mean"].get<double>(),
            0.5 * fixed["metrics"]["overcurrent_a_s"]["mean"].get<double>());
  EXPECT_LT(self["metrics"]["overcurrent_a_s"]["p95"].get<double>(),
            fixed["metrics"]["overcurrent_a_s"]["p95"].get<double>());
  EXPECT_LT(self["metrics"]["current_peak_a"]["p95"].get<double>(),
            fixed["metrics"]["current_peak_a"]["p95"].get<double>());
  EXPECT_LE(self["failures"].size(), fixed["failures"].size());
  // The causal floor cuts each of them at 0.9 of the oracle or better.
  EXPECT_GT(self["floor"]["floor_throughput_ratio"]["worst"].get<double>(), 0.9);
}

}  // namespace

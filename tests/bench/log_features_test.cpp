// The logs as mills see them: hardness profiles and whorls drawn inside their ranges,
// covering them, well-formed for the scenario loader, and leaving the rest of a log as it
// was.
#include "bench/log_features.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench/outputs.hpp"
#include "bench/population.hpp"
#include "plant_sim/scenario.hpp"

#include "paper_scenario.hpp"

namespace {

using bench::LogFeatureRanges;
using plant_sim::LogSpec;

constexpr int kDraws = 3000;

LogSpec plain_log(double length_m) {
  return LogSpec{length_m, 30.0, 34.0, 1.0, {}, {}, 1.0, {}, {}, {}};
}

bool in(double v, const double (&range)[2]) {
  return v >= range[0] - 1e-12 && v <= range[1] + 1e-12;
}

// What the draws covered, over many logs.
struct Seen {
  bool soft = false;
  bool hard = false;
  bool butt_at_entry = false;
  bool butt_at_exit = false;
  bool whorl = false;
  bool plain = false;
  double shortest_ramp_m = 1.0;
  double longest_ramp_m = 0.0;
  double lowest = 10.0;
  double highest = 0.0;
};

// Each plateau's factor lies in the soft or the hard range (or the butt's), each ramp's
// length in the ramps' range; the points rise strictly inside the log.
void check_profile(const LogSpec& log, const LogFeatureRanges& r, Seen& seen) {
  const auto& p = log.hardness_profile;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_GE(p[i].at_m, 0.0);
    ASSERT_LE(p[i].at_m, log.length_m);
    if (i > 0) {
      ASSERT_GT(p[i].at_m, p[i - 1].at_m);
    }
    const double f = p[i].factor;
    if (f != 1.0) {
      ASSERT_TRUE(in(f, r.soft_factor) || in(f, r.hard_factor) || in(f, r.butt_factor)) << f;
      seen.soft = seen.soft || f < 1.0;
      seen.hard = seen.hard || f > r.butt_factor[1];
      seen.lowest = std::min(seen.lowest, f);
      seen.highest = std::max(seen.highest, f);
    }
    if (i > 0 && (p[i].factor == 1.0) != (p[i - 1].factor == 1.0)) {
      const double ramp = p[i].at_m - p[i - 1].at_m;
      ASSERT_TRUE(in(ramp, r.ramp_m)) << ramp;
      seen.shortest_ramp_m = std::min(seen.shortest_ramp_m, ramp);
      seen.longest_ramp_m = std::max(seen.longest_ramp_m, ramp);
    }
  }
  seen.plain = seen.plain || p.empty();
}

TEST(LogFeatures, StayInTheirRangesAndCoverThem) {
  const LogFeatureRanges r;
  Seen seen;
  for (int i = 0; i < kDraws; ++i) {
    LogSpec log = plain_log(4.0);
    const bool butt_first = i % 2 == 0;
    bench::draw_log_features(static_cast<std::uint64_t>(i) * 7919U + 1U, butt_first, r, log);
    check_profile(log, r, seen);
    const auto& p = log.hardness_profile;
    if (!p.empty() && p.front().at_m == 0.0) {
      ASSERT_TRUE(butt_first);
      ASSERT_TRUE(in(p.front().factor, r.butt_factor));
      seen.butt_at_entry = true;
    }
    if (!p.empty() && p.back().at_m == log.length_m) {
      ASSERT_FALSE(butt_first);
      seen.butt_at_exit = true;
    }
    for (std::size_t k = 1; k < log.knots.size(); ++k) {
      const auto& a = log.knots[k - 1];
      ASSERT_GE(log.knots[k].at_m, a.at_m + a.length_m);  // sorted, none overlapping
      if (k == 1) {
        ASSERT_TRUE(in(log.knots[k].at_m - a.at_m - a.length_m, r.whorl_gap_m));
      }
    }
    if (!log.knots.empty()) {
      ASSERT_GE(static_cast<int>(log.knots.size()), r.whorl_knots[0]);
      ASSERT_LE(static_cast<int>(log.knots.size()), r.whorl_knots[1]);
      ASSERT_LE(log.knots.back().at_m + log.knots.back().length_m, log.length_m);
      seen.whorl = true;
    }
  }
  EXPECT_TRUE(seen.soft && seen.hard && seen.plain && seen.whorl);
  EXPECT_TRUE(seen.butt_at_entry && seen.butt_at_exit);
  EXPECT_LT(seen.shortest_ramp_m, 0.06);
  EXPECT_GT(seen.longest_ramp_m, 0.49);
  EXPECT_LT(seen.lowest, 0.32);
  EXPECT_GT(seen.highest, 2.45);
}

TEST(LogFeatures, AreAPureFunctionOfTheirStream) {
  LogSpec a = plain_log(5.0);
  LogSpec b = plain_log(5.0);
  bench::draw_log_features(42, true, {}, a);
  bench::draw_log_features(42, true, {}, b);
  ASSERT_EQ(a.hardness_profile.size(), b.hardness_profile.size());
  for (std::size_t i = 0; i < a.hardness_profile.size(); ++i) {
    EXPECT_EQ(a.hardness_profile[i].at_m, b.hardness_profile[i].at_m);
    EXPECT_EQ(a.hardness_profile[i].factor, b.hardness_profile[i].factor);
  }
  EXPECT_EQ(a.knots.size(), b.knots.size());
}

TEST(LogFeatures, LeaveThePopulationsLogsAsTheyWereInAllElse) {
  const auto saw = saw::test::paper_scenario();
  bench::PopulationRanges knots_only;
  knots_only.features = false;
  int with_profile = 0;
  for (int i = 0; i < 300; ++i) {
    const auto plain = bench::random_log(1, i, saw, knots_only);
    const auto mill = bench::random_log(1, i, saw);
    EXPECT_EQ(plain.log.length_m, mill.log.length_m);
    EXPECT_EQ(plain.log.entry_diameter_cm, mill.log.entry_diameter_cm);
    EXPECT_EQ(plain.log.hardness, mill.log.hardness);
    EXPECT_EQ(plain.sensors.seed, mill.sensors.seed);
    EXPECT_TRUE(plain.log.hardness_profile.empty());
    for (const auto& k : plain.log.knots) {  // a whorl only adds knots
      EXPECT_TRUE(std::any_of(mill.log.knots.begin(), mill.log.knots.end(), [&](const auto& m) {
        return m.at_m == k.at_m && m.length_m == k.length_m && m.hardness == k.hardness;
      }));
    }
    with_profile += mill.log.hardness_profile.empty() ? 0 : 1;
  }
  EXPECT_GT(with_profile, 150);
}

TEST(LogFeatures, ALogWithThemIsAScenarioTheLoaderTakesBack) {
  const auto saw = saw::test::paper_scenario();
  for (int i = 0; i < 200; ++i) {
    const auto s = bench::random_log(1, i, saw);
    const auto again = plant_sim::parse_scenario(bench::scenario_json(s).dump());
    ASSERT_TRUE(again.scenario) << again.error;
    EXPECT_EQ(again.scenario->log.hardness_profile.size(), s.log.hardness_profile.size());
    EXPECT_EQ(again.scenario->log.knots.size(), s.log.knots.size());
  }
}

}  // namespace

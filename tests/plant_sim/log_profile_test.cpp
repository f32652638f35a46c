// The load law of tools/scenarios/README.md along the log.
#include "plant_sim/log_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

plant_sim::LogSpec paper_log() {
  plant_sim::LogSpec log{};
  log.length_m = 4.0;
  log.entry_diameter_cm = 22.0;
  log.exit_diameter_cm = 35.0;
  log.hardness = 1.0;
  log.knots = {{1.2, 0.06, 1.8}};
  return log;
}

constexpr double kKappa = 0.001196;

TEST(LogProfile, KjFollowsDiameterHardnessAndKnots) {
  const plant_sim::LogProfile p(paper_log(), kKappa);
  EXPECT_NEAR(p.kj_a_per_rpm(0.0), kKappa * 22.0, 1e-12);
  EXPECT_NEAR(p.kj_a_per_rpm(4.0), kKappa * 35.0, 1e-12);
  EXPECT_NEAR(p.kj_a_per_rpm(2.0), kKappa * 28.5, 1e-12);
  const double d_knot = 22.0 + 13.0 * 1.23 / 4.0;
  EXPECT_NEAR(p.kj_a_per_rpm(1.23), kKappa * 1.8 * d_knot, 1e-12);
  EXPECT_NEAR(p.kj_a_per_rpm(1.26), kKappa * (22.0 + 13.0 * 1.26 / 4.0), 1e-12);  // past it
  // Out of the wood: no load.
  EXPECT_EQ(p.kj_a_per_rpm(-0.01), 0.0);
  EXPECT_EQ(p.kj_a_per_rpm(4.01), 0.0);
  // The README's calibration: 17.9 A on the 22 cm face at 40 m/min (680 rpm).
  const double rpm_at_40_m_min = 40.0 / 60.0 / 0.098e-2;
  EXPECT_NEAR(p.kj_a_per_rpm(0.0) * rpm_at_40_m_min, 17.9, 0.05);
}

TEST(LogProfile, HardnessProfileInterpolatesAndHoldsBeyondTheEnds) {
  plant_sim::LogSpec log = paper_log();
  log.knots.clear();
  log.hardness = 2.0;
  log.hardness_profile = {{1.0, 1.0}, {3.0, 0.5}};
  const plant_sim::LogProfile p(log, kKappa);
  EXPECT_DOUBLE_EQ(p.hardness(0.2), 2.0);
  EXPECT_DOUBLE_EQ(p.hardness(2.0), 2.0 * 0.75);
  EXPECT_DOUBLE_EQ(p.hardness(3.9), 2.0 * 0.5);
}

TEST(LogProfile, OverlappingKnotsMultiply) {
  plant_sim::LogSpec log = paper_log();
  log.knots = {{1.0, 0.5, 1.5}, {1.2, 0.1, 2.0}};
  const plant_sim::LogProfile p(log, kKappa);
  EXPECT_DOUBLE_EQ(p.hardness(1.25), 3.0);
  EXPECT_DOUBLE_EQ(p.hardness(1.1), 1.5);
}

TEST(LogProfile, MaximumAndVolume) {
  const plant_sim::LogProfile p(paper_log(), kKappa);
  EXPECT_NEAR(p.max_kj_a_per_rpm(false), kKappa * 35.0, 1e-12);
  // The knot's far edge (exclusive), to the 1 mm grid the search uses.
  const double at_knot_end = kKappa * 1.8 * (22.0 + 13.0 * 1.26 / 4.0);
  EXPECT_NEAR(p.max_kj_a_per_rpm(true), at_knot_end, at_knot_end * 2e-4);
  // Frustum: pi L (r1^2 + r1 r2 + r2^2) / 3.
  EXPECT_NEAR(p.volume_m3(), M_PI * 4.0 * (0.11 * 0.11 + 0.11 * 0.175 + 0.175 * 0.175) / 3.0,
              1e-12);
}

}  // namespace

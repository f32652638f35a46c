// The gullet limit and the cut's height from the scanned log: a hand-worked blade, the
// limit's inverse proportion to the height, its "no limit" cases, and the chord geometry.
#include "control/gullet_limit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using control::Blade;
using control::ScannedLog;

// A log scanned for one diameter an end: its widths are its diameters.
constexpr ScannedLog<double> round_log(double length_m, double entry_cm, double exit_cm) {
  return {length_m, entry_cm, exit_cm, 0.0, 0.0};
}

// A 1 3/4 in pitch with a 16 mm gullet: 44.5 x 16 / 1.75 = 407 mm^2, at 35 m/s.
constexpr Blade<double> kBlade{44.5, 407.0, 35.0, 0.6};

TEST(GulletLimit, HoldsTheFilledShareOfTheGulletPerTooth) {
  // 0.6 x 407 mm^2 over a 300 mm cut is a 0.814 mm bite; 35 m/s over 44.5 mm is 786.5
  // teeth a second, so 0.640 m/s.
  const double feed = control::gullet_feed_m_s(kBlade, 30.0);
  EXPECT_NEAR(feed, 0.6 * 407.0 / 300.0 / 44.5 * 35.0, 1e-12);
  EXPECT_NEAR(feed, 0.6402, 1e-4);
  // The bite that feed gives fills exactly the share.
  const double bite_mm = feed * 44.5 / 35.0;
  EXPECT_NEAR(bite_mm * 300.0 / 407.0, 0.6, 1e-12);
}

TEST(GulletLimit, FallsInProportionToTheHeight) {
  EXPECT_NEAR(control::gullet_feed_m_s(kBlade, 15.0), 2.0 * control::gullet_feed_m_s(kBlade, 30.0),
              1e-12);
  Blade<double> faster = kBlade;
  faster.speed_m_s = 70.0;
  EXPECT_NEAR(control::gullet_feed_m_s(faster, 30.0), 2.0 * control::gullet_feed_m_s(kBlade, 30.0),
              1e-12);
}

TEST(GulletLimit, NoFillOrNoHeightIsNoLimit) {
  Blade<double> off = kBlade;
  off.fill = 0.0;
  EXPECT_EQ(control::gullet_feed_m_s(off, 30.0), 0.0);
  EXPECT_EQ(control::gullet_feed_m_s(kBlade, 0.0), 0.0);
  EXPECT_EQ(control::gullet_feed_m_s(kBlade, -3.0), 0.0);
  EXPECT_EQ(control::gullet_feed_m_s(kBlade, std::numeric_limits<double>::quiet_NaN()), 0.0);
  off = kBlade;
  off.fill = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(control::gullet_feed_m_s(off, 30.0), 0.0);
}

TEST(CutHeight, ChordOfARoundSection) {
  EXPECT_DOUBLE_EQ(control::chord_cm(40.0, 0.0), 40.0);
  EXPECT_DOUBLE_EQ(control::chord_cm(10.0, 3.0), 8.0);  // 3-4-5
  EXPECT_DOUBLE_EQ(control::chord_cm(10.0, -3.0), 8.0);
  EXPECT_EQ(control::chord_cm(10.0, 5.0), 0.0);
  EXPECT_EQ(control::chord_cm(10.0, 6.0), 0.0);
}

TEST(CutHeight, TallestOverASpanIsAtItsThickerEnd) {
  const ScannedLog<double> log = round_log(4.0, 40.0, 46.0);
  // 1.4 m along: 40 + 6 x 0.35 = 42.1 cm.
  EXPECT_NEAR(control::tallest_cut_cm(log, 15.0, 1.0, 1.4), control::chord_cm(42.1, 15.0), 1e-12);
  const ScannedLog<double> reversed = round_log(4.0, 46.0, 40.0);
  EXPECT_NEAR(control::tallest_cut_cm(reversed, 15.0, 1.0, 1.4), control::chord_cm(44.5, 15.0),
              1e-12);
  // Past the ends the log is as at its ends.
  EXPECT_NEAR(control::tallest_cut_cm(log, 0.0, -1.0, 9.0), 46.0, 1e-12);
  EXPECT_NEAR(control::tallest_cut_cm(log, 0.0, -1.0, -0.5), 40.0, 1e-12);
}

TEST(CutHeight, TheLargestLogWithinTheScannersAccuracy) {
  const ScannedLog<double> oval{4.0, 44.0, 50.0, 40.0, 46.0};
  const ScannedLog<double> grown = control::largest_within(oval, 0.5);
  EXPECT_EQ(grown.length_m, 4.0);
  EXPECT_EQ(grown.entry_diameter_cm, 44.5);
  EXPECT_EQ(grown.exit_diameter_cm, 50.5);
  EXPECT_EQ(grown.entry_width_cm, 40.5);
  EXPECT_EQ(grown.exit_width_cm, 46.5);
  // A width not given stays so: it follows its grown diameter.
  const ScannedLog<double> round = control::largest_within(round_log(4.0, 40.0, 46.0), 0.5);
  EXPECT_EQ(round.entry_width_cm, 0.0);
  EXPECT_EQ(control::entry_width_cm(round), 40.5);
  // Every plane cuts it taller, where the scan had wood and where it had none.
  for (const double s : {0.0, 10.0, 19.9, 20.1, 23.0}) {
    EXPECT_GT(control::tallest_cut_cm(grown, s, 0.0, 4.0),
              control::tallest_cut_cm(oval, s, 0.0, 4.0))
        << s;
  }
  // No accuracy, or a nonsense one, leaves the scan as it is.
  for (const double t : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    const ScannedLog<double> same = control::largest_within(oval, t);
    EXPECT_EQ(same.entry_diameter_cm, 44.0) << t;
    EXPECT_EQ(same.exit_width_cm, 46.0) << t;
  }
}

TEST(CutHeight, AnUnscannedLogHasNoHeight) {
  EXPECT_EQ(control::tallest_cut_cm(round_log(0.0, 0.0, 0.0), 5.0, 0.0, 1.0), 0.0);
}

TEST(CutHeight, APlaneMustCutTheLogAtOneEndAtLeast) {
  const ScannedLog<double> log = round_log(4.0, 40.0, 46.0);
  EXPECT_TRUE(control::plane_in_log(log, 0.0));
  EXPECT_TRUE(control::plane_in_log(log, -19.9));
  EXPECT_TRUE(control::plane_in_log(log, 20.0));  // air at the entry end, wood at the exit
  EXPECT_TRUE(control::plane_in_log(log, -22.9));
  EXPECT_FALSE(control::plane_in_log(log, 23.0));  // misses the log
  const ScannedLog<double> reversed = round_log(4.0, 46.0, 40.0);
  EXPECT_TRUE(control::plane_in_log(reversed, 21.0));  // leaves the wood before the exit
  EXPECT_FALSE(control::plane_in_log(reversed, -23.0));
  EXPECT_FALSE(control::plane_in_log(log, std::numeric_limits<double>::quiet_NaN()));
}

TEST(CutHeight, APlaneOutsideTheEntryEndEntersTheWoodWhereTheConeReachesIt) {
  const ScannedLog<double> log = round_log(4.0, 40.0, 46.0);
  EXPECT_EQ(control::wood_from_m(log, 19.9), 0.0);
  EXPECT_NEAR(control::wood_from_m(log, 21.0), 4.0 * 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(control::wood_from_m(log, -22.0), 4.0 * 2.0 / 3.0, 1e-12);
  // The chord there is nil, and just past it the plane is in wood.
  EXPECT_NEAR(control::chord_cm(control::scanned_diameter_cm(log, 4.0 / 3.0), 21.0), 0.0, 1e-5);
  EXPECT_GT(control::chord_cm(control::scanned_diameter_cm(log, 1.4), 21.0), 0.0);
  EXPECT_EQ(control::wood_from_m(log, 23.0), 0.0);
  EXPECT_EQ(control::wood_from_m(round_log(0.0, 0.0, 0.0), 5.0), 0.0);
}

// A log narrower at its exit end: a plane outside that end's bark leaves the wood where
// the cone's radius falls to it, and enters it at the face.
TEST(CutHeight, APlaneOutsideTheExitEndLeavesTheWoodWhereTheConeFallsToIt) {
  const ScannedLog<double> log = round_log(4.0, 46.0, 40.0);
  EXPECT_EQ(control::air_from_m(log, 19.9), 0.0);  // cuts the exit end
  EXPECT_NEAR(control::air_from_m(log, 21.0), 4.0 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(control::air_from_m(log, -22.0), 4.0 * 1.0 / 3.0, 1e-12);
  EXPECT_EQ(control::wood_from_m(log, 21.0), 0.0);
  // The chord there is nil, and just before it the plane is in wood.
  EXPECT_NEAR(control::chord_cm(control::scanned_diameter_cm(log, 8.0 / 3.0), 21.0), 0.0, 1e-5);
  EXPECT_GT(control::chord_cm(control::scanned_diameter_cm(log, 2.6), 21.0), 0.0);
  EXPECT_EQ(control::air_from_m(log, 23.0), 0.0);  // misses the log
  EXPECT_EQ(control::air_from_m(round_log(4.0, 40.0, 46.0), 21.0), 0.0);
  EXPECT_EQ(control::air_from_m(round_log(0.0, 0.0, 0.0), 5.0), 0.0);
}

// An oval log, taller than wide: its widths place the planes, its largest diameters give
// the chord's height.
TEST(CutHeight, AnOvalLogsWidthsPlaceThePlanesAndItsHeightsTheChord) {
  const ScannedLog<double> oval{4.0, 40.0, 46.0, 36.0, 42.0};
  EXPECT_DOUBLE_EQ(control::section_chord_cm(40.0, 36.0, 0.0), 40.0);
  EXPECT_NEAR(control::section_chord_cm(40.0, 36.0, 9.0), 40.0 * std::sqrt(0.75), 1e-12);
  EXPECT_EQ(control::section_chord_cm(40.0, 36.0, 18.0), 0.0);
  EXPECT_EQ(control::section_chord_cm(40.0, 0.0, 1.0), 0.0);
  EXPECT_NEAR(control::tallest_cut_cm(oval, 15.0, 0.0, 0.0), 40.0 * std::sqrt(1.0 - 25.0 / 36.0),
              1e-12);
  EXPECT_TRUE(control::plane_in_log(oval, 20.9));
  EXPECT_FALSE(control::plane_in_log(oval, 21.0));  // inside the 46 cm, outside the 42
  // Outside the entry end's 18 cm half-width: the wood from where the width reaches it.
  EXPECT_NEAR(control::wood_from_m(oval, 19.0), 4.0 / 3.0, 1e-12);
  EXPECT_EQ(control::wood_from_m(round_log(4.0, 40.0, 46.0), 19.0), 0.0);
  const ScannedLog<double> reversed{4.0, 46.0, 40.0, 42.0, 36.0};
  EXPECT_NEAR(control::air_from_m(reversed, 19.0), 8.0 / 3.0, 1e-12);
}

}  // namespace

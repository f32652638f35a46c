// The whole log's geometry (plant_sim/stem.hpp) and the cut of each pass it gives the load
// law (log_profile.hpp): setworks, chords, hardness across the stem, and whorls whose
// branches cross each plane where the geometry puts them.
#include "plant_sim/stem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant_sim/log_profile.hpp"

namespace {

using plant_sim::LogProfile;
using plant_sim::LogSpec;

constexpr double kKappa = 0.001196;

LogSpec round_log(double diameter_cm) {
  LogSpec log{};
  log.length_m = 3.0;
  log.entry_diameter_cm = diameter_cm;
  log.exit_diameter_cm = diameter_cm;
  log.hardness = 1.0;
  return log;
}

// One branch towards the blade's side, rising 30 degrees towards the exit face.
LogSpec whorled_log() {
  LogSpec log = round_log(30.0);
  log.whorls = {{1.0, {{0.0, 30.0, 4.0, 2.5}}}};
  log.setworks = plant_sim::Setworks{10.0, {3.0, 3.0, 3.0}, 0.5};
  return log;
}

TEST(Stem, TheSetworksStepsEachPlaneByABoardAndTheKerf) {
  const auto offsets = plant_sim::pass_offsets_cm(whorled_log());
  ASSERT_EQ(offsets.size(), 4U);
  EXPECT_DOUBLE_EQ(offsets[0], 10.0);
  EXPECT_DOUBLE_EQ(offsets[1], 6.5);
  EXPECT_DOUBLE_EQ(offsets[3], -0.5);
  EXPECT_EQ(plant_sim::pass_offsets_cm(round_log(30.0)).size(), 1U) << "one cut, at the pith";
  EXPECT_EQ(LogProfile::passes(whorled_log()), 4U);
}

TEST(Stem, APlaneCutsTheChordOfTheSection) {
  LogSpec log = round_log(30.0);
  const plant_sim::Section round = plant_sim::section_at(log, 1.0);
  EXPECT_DOUBLE_EQ(plant_sim::half_chord_cm(round, 9.0), 12.0);  // 9, 12, 15
  EXPECT_DOUBLE_EQ(plant_sim::half_chord_cm(round, 0.0), 15.0);
  EXPECT_EQ(plant_sim::half_chord_cm(round, 15.5), 0.0) << "past the bark: no wood";
  log.ovality = 1.5;
  EXPECT_DOUBLE_EQ(plant_sim::half_chord_cm(plant_sim::section_at(log, 1.0), 9.0), 18.0);
}

// Tabulated, the cut through the pith of a round stem is the single-pass law exactly.
TEST(Stem, ThroughThePithWithoutRadialHardnessItIsTheSinglePassLaw) {
  LogSpec log = round_log(22.0);
  log.exit_diameter_cm = 35.0;
  log.knots = {{1.2, 0.06, 1.8}};
  const LogProfile single(log, kKappa);
  log.setworks = plant_sim::Setworks{0.0, {}, 0.4};
  const LogProfile tabulated(log, kKappa);
  for (const double x : {0.0, 0.3337, 1.23, 2.0, 2.9999, 3.0}) {
    EXPECT_NEAR(tabulated.kj_a_per_rpm(x), single.kj_a_per_rpm(x), 1e-12) << x;
    EXPECT_NEAR(tabulated.cut_height_cm(x), single.diameter_cm(x), 1e-12) << x;
  }
  EXPECT_NEAR(tabulated.volume_m3(), single.volume_m3(), 1e-6);
}

// Linear from 1 at the pith to 2 at the bark: through the pith the integral is 3 r, or
// 1.5 times the diameter; across a plane at half the radius it is the mean over the chord.
TEST(Stem, HardnessAcrossTheStemIsIntegratedOverTheCut) {
  LogSpec log = round_log(30.0);
  log.radial_hardness = {{0.0, 1.0}, {1.0, 2.0}};
  const plant_sim::Section c = plant_sim::section_at(log, 1.0);
  EXPECT_NEAR(plant_sim::hardness_height_cm(log, c, 0.0), 45.0, 1e-9);
  // At y = 7.5 the chord runs |z| <= 12.99; the factor is 1 + sqrt(7.5^2 + z^2) / 15.
  double expected = 0.0;
  constexpr int kSteps = 20000;
  const double half = plant_sim::half_chord_cm(c, 7.5);
  for (int i = 0; i < kSteps; ++i) {
    const double z = -half + (i + 0.5) * 2.0 * half / kSteps;
    expected += (1.0 + std::hypot(7.5, z) / 15.0) * 2.0 * half / kSteps;
  }
  EXPECT_NEAR(plant_sim::hardness_height_cm(log, c, 7.5), expected, 1e-3 * expected);
  log.setworks = plant_sim::Setworks{7.5, {}, 0.4};
  EXPECT_NEAR(LogProfile(log, kKappa).kj_a_per_rpm(1.0), kKappa * expected,
              2e-3 * kKappa * expected);
}

// The branch leaves the pith at 1.0 m and climbs 30 degrees: it meets the plane s at
// 1.0 + s tan 30 / 100 m, later in each pass further out, and never the planes behind the
// pith. Its section there is 4 cm tall and 4 / cos 30 cm long.
TEST(Stem, AWhorlsBranchCrossesEachPlaneWhereTheGeometryPutsIt) {
  const LogSpec log = whorled_log();
  const double tan30 = std::tan(std::numbers::pi / 6.0);
  for (const double s : {10.0, 6.5, 3.0}) {
    const auto k = plant_sim::branch_crossings(log, s);
    ASSERT_EQ(k.size(), 1U) << s;
    EXPECT_NEAR(k[0].at_m, 1.0 + s * tan30 / 100.0, 1e-12) << s;
    EXPECT_NEAR(k[0].z_cm, 0.0, 1e-12);
    EXPECT_NEAR(k[0].half_length_m, 0.02 / std::cos(std::numbers::pi / 6.0), 1e-12);
    EXPECT_NEAR(plant_sim::crossing_height_cm(k[0], k[0].at_m, 20.0), 4.0, 1e-9);
    EXPECT_EQ(plant_sim::crossing_height_cm(k[0], k[0].at_m + 0.03, 20.0), 0.0);
  }
  EXPECT_TRUE(plant_sim::branch_crossings(log, -0.5).empty()) << "it grows the other way";
  EXPECT_TRUE(plant_sim::branch_crossings(log, 16.0).empty()) << "outside the stem";
}

// In each pass the knot adds its hardness less the wood's over the height it takes up.
TEST(Stem, EachPassCutsTheKnotAtItsPlace) {
  const LogSpec log = whorled_log();
  const double tan30 = std::tan(std::numbers::pi / 6.0);
  for (std::size_t pass = 0; pass < 3; ++pass) {
    const LogProfile p(log, kKappa, pass);
    const double s = p.offset_cm();
    const double chord_cm = 2.0 * std::sqrt(15.0 * 15.0 - s * s);
    const double at = 1.0 + s * tan30 / 100.0;
    // Tabulated every millimetre: the knot's rounded top within 0.01 mm of its height.
    EXPECT_NEAR(p.kj_a_per_rpm(at), kKappa * (chord_cm + 1.5 * 4.0), 3e-3 * kKappa) << pass;
    EXPECT_NEAR(p.kj_a_per_rpm(at - 0.05), kKappa * chord_cm, 1e-9) << pass;
    EXPECT_NEAR(p.cut_height_cm(at), chord_cm, 1e-9);
    EXPECT_NEAR(p.max_kj_a_per_rpm(false), kKappa * chord_cm, 1e-9);
  }
}

// The carriage carries what the earlier passes left: the section behind their plane.
TEST(Stem, ThePassesLeaveLessOnTheCarriage) {
  const LogSpec log = whorled_log();
  const plant_sim::Section c = plant_sim::section_at(log, 1.0);
  EXPECT_NEAR(plant_sim::area_below_cm2(c, 0.0), 0.5 * std::numbers::pi * 225.0, 1e-9);
  EXPECT_NEAR(plant_sim::area_below_cm2(c, 20.0), std::numbers::pi * 225.0, 1e-9);
  const double whole = std::numbers::pi * 0.15 * 0.15 * 3.0;
  EXPECT_NEAR(LogProfile(log, kKappa, 0).volume_m3(), whole, 1e-9);
  double before = whole;
  for (std::size_t pass = 1; pass < 4; ++pass) {
    const double v = LogProfile(log, kKappa, pass).volume_m3();
    EXPECT_LT(v, before) << pass;
    before = v;
  }
}

// A plane outside the entry end's bark, inside the exit end's: the blade is in air up to
// where the cone's radius reaches the plane, and in wood from there.
TEST(Stem, AnOpeningCutEntersTheWoodWhereTheTaperReachesItsPlane) {
  LogSpec log = round_log(30.0);
  log.exit_diameter_cm = 42.0;  // the radius 15 to 21 cm over 3 m
  log.setworks = plant_sim::Setworks{18.0, {}, 0.4};
  const LogProfile cut(log, kKappa);
  EXPECT_NEAR(cut.wood_from_m(), 1.5, 1e-9);  // radius 18 cm halfway
  EXPECT_EQ(cut.kj_a_per_rpm(1.4), 0.0);
  EXPECT_EQ(cut.cut_height_cm(1.4), 0.0);
  EXPECT_GT(cut.kj_a_per_rpm(1.6), 0.0);
  log.setworks = plant_sim::Setworks{14.0, {}, 0.4};
  EXPECT_EQ(LogProfile(log, kKappa).wood_from_m(), 0.0);
  EXPECT_EQ(LogProfile(round_log(30.0), kKappa).wood_from_m(), 0.0);
}

// A log narrower at its exit end, cut outside that end's bark: wood from the face to
// where the cone's radius falls to the plane, air from there.
TEST(Stem, ACutOutsideTheExitEndLeavesTheWoodWhereTheTaperFallsToItsPlane) {
  LogSpec log = round_log(42.0);
  log.exit_diameter_cm = 30.0;  // the radius 21 to 15 cm over 3 m
  log.setworks = plant_sim::Setworks{-18.0, {}, 0.4};
  const LogProfile cut(log, kKappa);
  EXPECT_NEAR(cut.wood_to_m(), 1.5, 1e-9);  // radius 18 cm halfway
  EXPECT_EQ(cut.wood_from_m(), 0.0);
  EXPECT_GT(cut.kj_a_per_rpm(1.4), 0.0);
  EXPECT_EQ(cut.kj_a_per_rpm(1.6), 0.0);
  EXPECT_EQ(cut.cut_height_cm(1.6), 0.0);
  log.setworks = plant_sim::Setworks{14.0, {}, 0.4};
  EXPECT_EQ(LogProfile(log, kKappa).wood_to_m(), log.length_m);
  EXPECT_EQ(LogProfile(round_log(30.0), kKappa).wood_to_m(), 3.0);
}

}  // namespace

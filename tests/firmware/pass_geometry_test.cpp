// The log and the pass as the link's commands give them (firmware/pass_geometry.hpp): what
// each cycle command's numbers change, and the plane that misses the scanned log.
#include "firmware/pass_geometry.hpp"

#include <gtest/gtest.h>

namespace {

using firmware::CycleArguments;
using firmware::CycleCommand;
using firmware::PassGeometry;

constexpr CycleArguments kNone{0, {}};
constexpr CycleArguments kLog{3, {4.0F, 40.0F, 46.0F}};

CycleArguments plane(float s) {
  return {1, {s, 0.0F, 0.0F}};
}

TEST(PassGeometry, LoadedTakesTheScannedLogAndForgetsThePlane) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  EXPECT_FLOAT_EQ(g.log.length_m, 4.0F);
  EXPECT_FLOAT_EQ(g.log.entry_diameter_cm, 40.0F);
  EXPECT_FLOAT_EQ(g.log.exit_diameter_cm, 46.0F);
  firmware::adopt(g, CycleCommand::start, plane(15.0F));
  EXPECT_TRUE(g.offset_known);
  EXPECT_FLOAT_EQ(g.offset_cm, 15.0F);
  // A plain LOADED: a log the scanner did not see, and no plane.
  firmware::adopt(g, CycleCommand::log_loaded, kNone);
  EXPECT_EQ(g.log.length_m, 0.0F);
  EXPECT_FALSE(g.offset_known);
}

TEST(PassGeometry, EachPassHasItsOwnPlaneOrNone) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  firmware::adopt(g, CycleCommand::start, plane(15.0F));
  firmware::adopt(g, CycleCommand::next_board, plane(9.6F));
  EXPECT_FLOAT_EQ(g.offset_cm, 9.6F);
  firmware::adopt(g, CycleCommand::next_board, kNone);
  EXPECT_FALSE(g.offset_known);
  // Nothing else touches them.
  firmware::adopt(g, CycleCommand::next_board, plane(-3.0F));
  for (CycleCommand c : {CycleCommand::hold, CycleCommand::resume, CycleCommand::stop,
                         CycleCommand::home, CycleCommand::last_board}) {
    firmware::adopt(g, c, kNone);
  }
  EXPECT_TRUE(g.offset_known);
  EXPECT_FLOAT_EQ(g.offset_cm, -3.0F);
  EXPECT_FLOAT_EQ(g.log.length_m, 4.0F);
}

TEST(PassGeometry, APlaneMustCutTheScannedLogAtOneEnd) {
  PassGeometry g{};
  EXPECT_TRUE(firmware::admits(g, CycleCommand::start, plane(60.0F)));  // nothing scanned
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  EXPECT_TRUE(firmware::admits(g, CycleCommand::start, plane(19.9F)));
  EXPECT_TRUE(firmware::admits(g, CycleCommand::start, plane(21.0F)));   // an opening cut
  EXPECT_FALSE(firmware::admits(g, CycleCommand::start, plane(23.0F)));  // air at 46 cm
  EXPECT_FALSE(firmware::admits(g, CycleCommand::next_board, plane(-23.5F)));
  EXPECT_TRUE(firmware::admits(g, CycleCommand::next_board, kNone));
  EXPECT_TRUE(firmware::admits(g, CycleCommand::log_loaded, kLog));
}

// Each pass knows where its plane meets the wood: at the face, or partway along for an
// opening cut; a new log, or a pass without a plane, at the face.
TEST(PassGeometry, EachPassKnowsWhereItsPlaneMeetsTheWood) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  firmware::adopt(g, CycleCommand::start, plane(21.0F));
  EXPECT_NEAR(g.wood_from_m, 4.0F / 3.0F, 1e-5F);
  firmware::adopt(g, CycleCommand::next_board, plane(15.0F));
  EXPECT_EQ(g.wood_from_m, 0.0F);
  firmware::adopt(g, CycleCommand::next_board, plane(-22.0F));
  EXPECT_NEAR(g.wood_from_m, 8.0F / 3.0F, 1e-5F);
  firmware::adopt(g, CycleCommand::next_board, kNone);
  EXPECT_EQ(g.wood_from_m, 0.0F);
  firmware::adopt(g, CycleCommand::start, plane(21.0F));
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  EXPECT_EQ(g.wood_from_m, 0.0F);
}

// A log loaded large end first: a plane outside the exit end's bark is taken, and the
// pass knows where it leaves the wood; one through both ends runs to the tail.
TEST(PassGeometry, EachPassKnowsWhereItsPlaneLeavesTheWood) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::log_loaded, CycleArguments{3, {4.0F, 46.0F, 40.0F}});
  EXPECT_TRUE(firmware::admits(g, CycleCommand::start, plane(21.0F)));
  EXPECT_FALSE(firmware::admits(g, CycleCommand::start, plane(23.0F)));
  firmware::adopt(g, CycleCommand::start, plane(21.0F));
  EXPECT_NEAR(g.air_from_m, 8.0F / 3.0F, 1e-5F);
  EXPECT_EQ(g.wood_from_m, 0.0F);
  firmware::adopt(g, CycleCommand::next_board, plane(15.0F));
  EXPECT_EQ(g.air_from_m, 0.0F);
  firmware::adopt(g, CycleCommand::next_board, plane(21.0F));
  firmware::adopt(g, CycleCommand::next_board, kNone);
  EXPECT_EQ(g.air_from_m, 0.0F);
}

// An oval log's widths come with its diameters, and the planes are placed on them.
// The scan speaks for the pass only with a plane through a scanned log.
TEST(PassGeometry, APlaneIsScannedOnlyThroughAScannedLog) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::start, plane(5.0F));
  EXPECT_FALSE(firmware::plane_scanned(g)) << "no log scanned";
  firmware::adopt(g, CycleCommand::log_loaded, kLog);
  EXPECT_FALSE(firmware::plane_scanned(g)) << "no plane yet";
  firmware::adopt(g, CycleCommand::start, plane(5.0F));
  EXPECT_TRUE(firmware::plane_scanned(g));
  firmware::adopt(g, CycleCommand::next_board, kNone);
  EXPECT_FALSE(firmware::plane_scanned(g));
}

TEST(PassGeometry, AnOvalLogsWidthsPlaceItsPlanes) {
  PassGeometry g{};
  firmware::adopt(g, CycleCommand::log_loaded,
                  CycleArguments{5, {4.0F, 40.0F, 46.0F, 36.0F, 42.0F}});
  EXPECT_FLOAT_EQ(g.log.entry_width_cm, 36.0F);
  EXPECT_FLOAT_EQ(g.log.exit_width_cm, 42.0F);
  EXPECT_FALSE(firmware::admits(g, CycleCommand::start, plane(21.5F)));
  firmware::adopt(g, CycleCommand::start, plane(19.0F));
  EXPECT_NEAR(g.wood_from_m, 4.0F / 3.0F, 1e-5F);
  firmware::adopt(g, CycleCommand::log_loaded, kLog);  // a round log's: no widths
  EXPECT_EQ(g.log.entry_width_cm, 0.0F);
}

}  // namespace

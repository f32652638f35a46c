// The cables between the simulated board and the virtual sawmill (rig::PlantWiring): the
// plant's sensors and signals at the board's pins, the board's pins at the plant.
#include "rig/plant_wiring.hpp"

#include <gtest/gtest.h>

#include "board/sim/board.hpp"
#include "board/sim/sim_board.hpp"
#include "plant_sim/sawmill.hpp"

namespace {

using hal::State;

plant_sim::Scenario quiet_scenario() {
  plant_sim::Scenario s;
  s.name = "quiet";
  s.log = {4.0, 30.0, 30.0, 1.0, {}, {}, 1.0, {}, {}, {}};
  s.saw = {17.9, 18.0, 0.001196, 0.15};
  s.sensors = {0.0, 1};
  s.sensors.current_transducer = plant_sim::CurrentTransducer::ideal;
  return s;
}

// No measurement noise at all, so ADC readings are exact.
plant_sim::PlantConfig noiseless() {
  plant_sim::PlantConfig c;
  c.measurement.armature_current_noise_a = 0.0;
  c.measurement.tach_ripple_fraction = 0.0;
  return c;
}

struct Wired {
  explicit Wired(const plant_sim::PlantConfig& config = {}) : plant(quiet_scenario(), config) {}
  plant_sim::Sawmill plant;
  rig::PlantWiring wiring{plant};
  board::sim::SimBoard board{wiring};
};

TEST(PlantWiring, TheBoardsInputsReportThePlant) {
  Wired w;
  auto& b = w.board;
  EXPECT_EQ(b.at_loading().state().value, State::active);
  EXPECT_EQ(b.at_entry().state().value, State::inactive);
  EXPECT_EQ(b.emergency_stop().state().value, State::inactive);
  EXPECT_EQ(b.drive_ready().state().value, State::active);
  EXPECT_EQ(b.forward_limit().state().value, State::inactive);
  w.plant.console().emergency_stop = true;
  EXPECT_EQ(b.emergency_stop().state().value, State::active);
  EXPECT_EQ(b.drive_ready().state().value, State::inactive);  // the chain feeds the drive
  w.plant.console().emergency_stop = false;
  w.plant.drive().set_faulted(true);
  EXPECT_EQ(b.drive_ready().state().value, State::inactive);
}

TEST(PlantWiring, TheConvertersReadThePlantsSignals) {
  Wired w(noiseless());
  // Idle: 18 A no-load current, 0 rpm, 0 A armature.
  const auto saw = w.board.saw_current().read();
  ASSERT_TRUE(saw.ok());
  EXPECT_EQ(saw.value, board::sim::kSawCurrentScaling.to_counts(18.0F));
  EXPECT_EQ(w.board.tachometer().read().value, 2048);
  EXPECT_EQ(w.board.armature_current().read().value, 2048);
}

TEST(PlantWiring, TheComputerDrivesTheCarriageThroughThePins) {
  Wired w;
  auto& b = w.board;
  b.computer_select().set_active();
  b.drive_forward().set_active();
  b.drive_reference().write(board::sim::kDriveReferenceScaling.to_counts(30.0F));
  b.advance(hal::Duration::milliseconds(500));
  EXPECT_NEAR(w.plant.truth().time_s, 0.5, 1e-12) << "the plant steps with the board's clock";
  EXPECT_GT(w.plant.truth().speed_rpm, 100.0);
  EXPECT_TRUE(w.plant.truth().computer_in_control);
  const auto tach = b.tachometer().read();
  EXPECT_NEAR(board::sim::kTachometerScaling.to_physical(tach.value), w.plant.truth().speed_rpm,
              w.plant.truth().speed_rpm * 0.015 + 1.0);
}

TEST(PlantWiring, ABoardOutOfResetLeavesTheDriveToTheBackup) {
  Wired w;
  w.board.advance(hal::Duration::milliseconds(100));
  EXPECT_FALSE(w.plant.truth().computer_in_control);
}

}  // namespace

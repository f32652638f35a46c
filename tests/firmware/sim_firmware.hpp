// The end-to-end tests' view of the host composition root (rig::SimulatedSaw), with
// the scenario loading and the assertions GoogleTest needs.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "paper_scenario.hpp"
#include "plant_sim/scenario.hpp"
#include "rig/simulated_saw.hpp"

namespace saw::test {

class SimFirmware : public rig::SimulatedSaw {
 public:
  using rig::SimulatedSaw::SimulatedSaw;

  // boot() and restart(), which must succeed.
  void power_up() { ASSERT_EQ(boot(), hal::Status::ok); }
  void power_cycle() { ASSERT_EQ(restart(), hal::Status::ok); }

  // Boots, takes over from the backup on the loading cam and confirms a log: ready for
  // START.
  void ready_to_start() {
    power_up();
    ASSERT_EQ(command("COMPUTER"), "OK");
    run_for_ms(50);
    ASSERT_EQ(state(), firmware::CycleState::idle);
    ASSERT_EQ(command("LOADED"), "OK");
  }
};

}  // namespace saw::test

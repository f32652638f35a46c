// The end-to-end tests' view of the host composition root (bench::SimulatedSaw), with
// the scenario loading and the assertions GoogleTest needs.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "bench/simulated_saw.hpp"
#include "paper_scenario.hpp"
#include "plant_sim/scenario.hpp"

namespace saw::test {

class SimFirmware : public bench::SimulatedSaw {
 public:
  using bench::SimulatedSaw::SimulatedSaw;

  void boot() { ASSERT_EQ(bench::SimulatedSaw::boot(), hal::Status::ok); }
  void restart() { ASSERT_EQ(bench::SimulatedSaw::restart(), hal::Status::ok); }

  // Boots, takes over from the backup on the loading cam and confirms a log: ready for
  // START.
  void ready_to_start() {
    boot();
    ASSERT_EQ(command("COMPUTER"), "OK");
    run_for_ms(50);
    ASSERT_EQ(state(), firmware::CycleState::idle);
    ASSERT_EQ(command("LOADED"), "OK");
  }
};

}  // namespace saw::test

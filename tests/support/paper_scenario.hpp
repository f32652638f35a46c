// The project's copy of the paper's field-test scenario, for any test that needs it.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "plant_sim/scenario.hpp"

namespace saw::test {

inline plant_sim::Scenario paper_scenario() {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/paper-fig6.json");
  EXPECT_TRUE(load.scenario) << load.error;
  return load.scenario.value_or(plant_sim::Scenario{});
}

}  // namespace saw::test

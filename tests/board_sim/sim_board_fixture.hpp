// A simulated board in front of a quiet uniform log, for the fake tests.
#pragma once

#include "board/sim/sim_board.hpp"
#include "plant_sim/scenario.hpp"

namespace saw::test {

inline plant_sim::Scenario quiet_scenario() {
  plant_sim::Scenario s;
  s.name = "quiet";
  s.log = {4.0, 30.0, 30.0, 1.0, {}, {}};
  s.saw = {17.9, 18.0, 0.001196, 0.15};
  s.sensors = {0.0, 1};
  return s;
}

// No measurement noise at all, so ADC readings are exact.
inline plant_sim::PlantConfig noiseless() {
  plant_sim::PlantConfig c;
  c.measurement.armature_current_noise_a = 0.0;
  c.measurement.tach_ripple_fraction = 0.0;
  return c;
}

}  // namespace saw::test

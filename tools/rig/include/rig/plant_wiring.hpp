// The cables between the simulated board and the virtual sawmill: the board's outputs
// become the plant's commands, the plant's signals and sensors the board's converter
// inputs and input pins. The only place that knows both sides.
#pragma once

#include "board/sim/machine.hpp"
#include "plant_sim/sawmill.hpp"

namespace rig {

class PlantWiring final : public board::sim::Machine {
 public:
  explicit PlantWiring(plant_sim::Sawmill& plant) : plant_(plant) {}

 private:
  void do_step(const board::sim::OutputState& outputs) override;
  double do_signal(board::sim::AnalogChannel channel) const override;
  bool do_active(board::sim::InputPin pin) const override;

  plant_sim::Sawmill& plant_;
};

}  // namespace rig

// The host's composition root: the firmware, in this process, on the simulated board in
// front of the virtual sawmill. The firmware's end-to-end tests and the bench's host
// target both use it.
#pragma once

#include <optional>

#include "firmware/firmware.hpp"
#include "firmware/production_log.hpp"
#include "rig/virtual_saw.hpp"

namespace rig {

// The simulated board's analog scaling, as the firmware takes it.
firmware::Scaling sim_scaling();

class SimulatedSaw : public VirtualSaw {
 public:
  explicit SimulatedSaw(const plant_sim::Scenario& scenario,
                        const plant_sim::PlantConfig& plant = {});

  // Starts the firmware (parameters, tuner, timers) and lets it settle for 100 ms.
  hal::Status boot() override;
  // A restart of the controller: the outputs drop to their reset levels and a fresh
  // firmware boots; the plant, the parameter store and the production log carry on.
  hal::Status restart();

  firmware::CycleState state() const override { return firmware_->status().state; }
  std::uint32_t latched_faults() const override { return firmware_->status().faults; }

  firmware::Firmware& firmware() { return *firmware_; }
  const firmware::Firmware& firmware() const { return *firmware_; }
  firmware::ProductionLog& production_log() { return log_; }
  const firmware::TickWindow& window() const { return firmware_->last_window(); }

 protected:
  void main_loop() override { firmware_->background(); }

 private:
  firmware::Io io();

  firmware::ProductionLog log_;
  std::optional<firmware::Firmware> firmware_;
};

}  // namespace rig

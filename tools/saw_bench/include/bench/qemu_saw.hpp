// The virtual saw with the firmware image under QEMU as its controller: the mps2-an386
// PIL image under qemu-system-arm. The simulated board's 5 ms timer becomes the lockstep
// frame exchange (qemu_link.hpp); its pins and operator port are read and driven from
// the frames, and the image's own loops, watchdog and background run on the emulated
// Cortex-M4.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/qemu_link.hpp"
#include "rig/virtual_saw.hpp"

namespace bench {

// Where the bench runs the firmware: in this process (rig::SimulatedSaw), or the image
// under QEMU (QemuSaw).
struct Target {
  bool qemu = false;
  QemuOptions qemu_options{};
};

// SysTick counts of each interrupt on the qemu target, one per tick that ran it, with
// the tick's number and the cycle state it left.
struct TickCost {
  std::uint32_t systick_counts;
  std::uint32_t tick;
  firmware::CycleState state;
};
struct TickCosts {
  std::vector<TickCost> speed_tick;
  std::vector<TickCost> load_tick;
};

class QemuSaw final : public rig::VirtualSaw {
 public:
  QemuSaw(const plant_sim::Scenario& scenario, const plant_sim::PlantConfig& plant,
          QemuOptions options);

  // Starts QEMU, waits for the image's hello and runs 100 ms of frames.
  hal::Status boot() override;
  firmware::CycleState state() const override;
  std::uint32_t latched_faults() const override { return last_outputs_.faults; }
  const std::string& link_error() const override { return link_error_; }
  const TickCosts& tick_costs() const { return costs_; }

 private:
  static void on_pil_tick(void* self);
  void pil_tick();
  board::mps2::pil::TickPayload sample_inputs();
  void apply_outputs(const board::mps2::pil::OutputsPayload& out);

  QemuOptions options_;
  QemuLink link_;
  std::string link_error_;
  board::mps2::pil::OutputsPayload last_outputs_{};
  TickCosts costs_;
};

}  // namespace bench

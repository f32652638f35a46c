// The host's composition root: the firmware on the simulated board in front of the
// virtual sawmill. The bench and the firmware's end-to-end tests both use it. Time moves
// in 1 ms steps; the background loop runs after each, as the main loop would between
// interrupts.
//
// On the qemu target the firmware is the mps2-an386 PIL image under QEMU instead: the
// simulated board's 5 ms timer becomes the lockstep frame exchange (qemu_link.hpp), its
// pins and operator port are read and driven from the frames, and the board's own
// loops, watchdog and background run on the emulated Cortex-M4.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/qemu_link.hpp"
#include "board/sim/sim_board.hpp"
#include "firmware/firmware.hpp"
#include "plant_sim/scenario.hpp"

namespace bench {

firmware::Scaling sim_scaling();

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

class SimulatedSaw {
 public:
  explicit SimulatedSaw(const plant_sim::Scenario& scenario,
                        const plant_sim::PlantConfig& plant = {}, Target target = {});
  SimulatedSaw(const SimulatedSaw&) = delete;
  SimulatedSaw& operator=(const SimulatedSaw&) = delete;
  SimulatedSaw(SimulatedSaw&&) = delete;
  SimulatedSaw& operator=(SimulatedSaw&&) = delete;
  ~SimulatedSaw() = default;

  // Starts the firmware (parameters, tuner, timers) and lets it settle for 100 ms.
  hal::Status boot();
  // A restart of the controller: the outputs drop to their reset levels and a fresh
  // firmware boots; the plant, the parameter store and the production log carry on.
  // Host target only.
  hal::Status restart();
  bool on_qemu() const { return target_.qemu; }
  // Why the PIL link ended (empty while it is up, and on the host target).
  const std::string& link_error() const { return link_error_; }
  const TickCosts& tick_costs() const { return costs_; }

  void run_for_ms(int ms);
  // Runs until done() or max_s of simulated time; returns whether done() happened.
  bool run_until(const std::function<bool()>& done, double max_s);

  // Sends a line and waits up to 0.5 s for its reply (the first line that is not
  // telemetry). "(no reply)" if none came.
  std::string command(const std::string& line);
  void inject(const std::vector<std::uint8_t>& bytes) { board_.operator_link().inject(bytes); }
  // Lines received and not yet taken by command().
  std::vector<std::string> take_lines();
  // Every telemetry line since the last call.
  std::vector<std::string> take_telemetry();
  const std::vector<std::string>& telemetry() const { return telemetry_; }

  board::sim::SimBoard& board() { return board_; }
  const board::sim::SimBoard& board() const { return board_; }
  plant_sim::Sawmill& plant() { return board_.plant(); }
  // The in-process firmware: host target only.
  firmware::Firmware& firmware() { return *firmware_; }
  const firmware::Firmware& firmware() const { return *firmware_; }
  firmware::ProductionLog& production_log() { return log_; }
  const firmware::TickWindow& window() const { return firmware_->last_window(); }
  // The cycle state and the latched faults, from either target.
  firmware::CycleState state() const;
  std::uint32_t latched_faults() const;
  // Called after every simulated millisecond.
  void on_step(std::function<void()> hook) { hook_ = std::move(hook); }
  // Keep only the last telemetry line (long runs that parse as they go).
  void keep_telemetry(bool all) { keep_all_telemetry_ = all; }

 private:
  firmware::Io io();
  void step_1ms();
  static void on_pil_tick(void* self);
  void pil_tick();

  board::sim::SimBoard board_;
  firmware::ProductionLog log_;
  std::unique_ptr<firmware::Firmware> firmware_;
  std::vector<std::string> lines_;
  std::vector<std::string> telemetry_;
  std::size_t telemetry_taken_ = 0;
  std::string partial_;
  std::function<void()> hook_;
  bool keep_all_telemetry_ = true;
  Target target_;
  QemuLink link_;
  std::string link_error_;
  board::mps2::pil::OutputsPayload last_outputs_{};
  TickCosts costs_;
};

}  // namespace bench

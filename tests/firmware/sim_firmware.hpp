// The firmware on the simulated board in front of the virtual sawmill: the host's
// composition root, for the end-to-end tests. Time moves in 1 ms steps; the background
// loop runs after each, as the main loop would between interrupts.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "board/sim/sim_board.hpp"
#include "firmware/firmware.hpp"
#include "plant_sim/scenario.hpp"

namespace saw::test {

inline plant_sim::Scenario paper_scenario() {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/paper-fig6.json");
  EXPECT_TRUE(load.scenario) << load.error;
  return *load.scenario;
}

inline firmware::Scaling sim_scaling() {
  return {board::sim::kSawCurrentScaling, board::sim::kTachometerScaling,
          board::sim::kArmatureCurrentScaling, board::sim::kDriveReferenceScaling};
}

class SimFirmware {
 public:
  explicit SimFirmware(const plant_sim::Scenario& scenario,
                       const plant_sim::PlantConfig& plant = {})
      : board_(scenario, plant) {
    firmware_ = std::make_unique<firmware::Firmware>(io(), sim_scaling(), log_);
  }

  // A restart of the controller: the outputs drop to their reset levels and a fresh
  // firmware boots, while the plant, the parameter store and the production log (which
  // lives outside the firmware object) carry on.
  void restart() {
    board_.speed_loop_timer().stop();
    board_.load_loop_timer().stop();
    board_.reset_outputs();
    firmware_.reset();
    firmware_ = std::make_unique<firmware::Firmware>(io(), sim_scaling(), log_);
    boot();
  }

  // Boots the firmware (parameters, tuner, timers) and lets it settle for 100 ms.
  void boot() {
    ASSERT_EQ(firmware_->start(), hal::Status::ok);
    run_for_ms(100);
  }

  // Boots, takes over from the backup on the loading cam and confirms a log: ready for
  // START.
  void ready_to_start() {
    boot();
    ASSERT_EQ(command("COMPUTER"), "OK");
    run_for_ms(50);
    ASSERT_EQ(state(), firmware::CycleState::idle);
    ASSERT_EQ(command("LOADED"), "OK");
  }

  void run_for_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      step_1ms();
    }
  }
  // Runs until done() or the limit; returns whether done() happened.
  bool run_until(const std::function<bool()>& done, double max_s) {
    const auto steps = static_cast<long>(max_s * 1000.0);
    for (long i = 0; i < steps; ++i) {
      if (done()) {
        return true;
      }
      step_1ms();
    }
    return done();
  }

  // Sends one line and waits (up to 0.5 s) for its reply, the first line that is not
  // telemetry.
  std::string command(const std::string& line) {
    std::vector<std::uint8_t> bytes(line.begin(), line.end());
    bytes.push_back('\n');
    board_.operator_link().inject(bytes);
    for (int i = 0; i < 500; ++i) {
      step_1ms();
      for (std::size_t k = 0; k < lines_.size(); ++k) {
        if (lines_[k].rfind("T ", 0) != 0) {
          std::string reply = lines_[k];
          lines_.erase(lines_.begin(), lines_.begin() + static_cast<long>(k) + 1);
          return reply;
        }
      }
    }
    return "(no reply)";
  }
  void inject(const std::vector<std::uint8_t>& bytes) { board_.operator_link().inject(bytes); }
  // Every complete line received so far, and forget them.
  std::vector<std::string> take_lines() {
    auto out = lines_;
    lines_.clear();
    return out;
  }
  std::vector<std::string> telemetry() const { return telemetry_; }

  board::sim::SimBoard& board() { return board_; }
  plant_sim::Sawmill& plant() { return board_.plant(); }
  firmware::Firmware& firmware() { return *firmware_; }
  const firmware::Firmware& firmware() const { return *firmware_; }
  const board::sim::SimBoard& board() const { return board_; }
  firmware::ProductionLog& production_log() { return log_; }
  const firmware::TickWindow& window() const { return firmware_->last_window(); }
  firmware::CycleState state() const { return firmware_->status().state; }
  // Per-millisecond hook, for tests that watch every step (interlock, entry feed).
  void on_step(std::function<void()> hook) { hook_ = std::move(hook); }

 private:
  firmware::Io io() {
    auto& b = board_;
    return {b.saw_current(),       b.tachometer(),    b.armature_current(),
            b.drive_reference(),   b.drive_forward(), b.drive_reverse(),
            b.computer_select(),   b.alarm(),         b.emergency_stop(),
            b.drive_ready(),       b.at_loading(),    b.at_entry(),
            b.log_face_at_blade(), b.tail_at_blade(), b.forward_limit(),
            b.reverse_limit(),     b.clock(),         b.speed_loop_timer(),
            b.load_loop_timer(),   b.operator_link(), b.watchdog(),
            b.parameter_store()};
  }

  void step_1ms() {
    board_.advance(hal::Duration::milliseconds(1));
    firmware_->background();
    for (std::uint8_t byte : board_.operator_link().take_output()) {
      if (byte == '\n') {
        if (partial_.rfind("T ", 0) == 0) {
          telemetry_.push_back(partial_);
        }
        lines_.push_back(partial_);
        partial_.clear();
      } else {
        partial_.push_back(static_cast<char>(byte));
      }
    }
    if (hook_) {
      hook_();
    }
  }

  board::sim::SimBoard board_;
  firmware::ProductionLog log_;
  std::unique_ptr<firmware::Firmware> firmware_;
  std::vector<std::string> lines_;
  std::vector<std::string> telemetry_;
  std::string partial_;
  std::function<void()> hook_;
};

}  // namespace saw::test

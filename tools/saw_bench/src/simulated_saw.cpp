#include "bench/simulated_saw.hpp"

namespace bench {

firmware::Scaling sim_scaling() {
  return {board::sim::kSawCurrentScaling, board::sim::kTachometerScaling,
          board::sim::kArmatureCurrentScaling, board::sim::kDriveReferenceScaling};
}

SimulatedSaw::SimulatedSaw(const plant_sim::Scenario& scenario, const plant_sim::PlantConfig& plant)
    : board_(scenario, plant),
      firmware_(std::make_unique<firmware::Firmware>(io(), sim_scaling(), log_)) {}

firmware::Io SimulatedSaw::io() {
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

hal::Status SimulatedSaw::boot() {
  const hal::Status status = firmware_->start();
  run_for_ms(100);
  return status;
}

hal::Status SimulatedSaw::restart() {
  board_.speed_loop_timer().stop();
  board_.load_loop_timer().stop();
  board_.reset_outputs();
  firmware_.reset();
  firmware_ = std::make_unique<firmware::Firmware>(io(), sim_scaling(), log_);
  return boot();
}

void SimulatedSaw::run_for_ms(int ms) {
  for (int i = 0; i < ms; ++i) {
    step_1ms();
  }
}

bool SimulatedSaw::run_until(const std::function<bool()>& done, double max_s) {
  const auto steps = static_cast<long>(max_s * 1000.0);
  for (long i = 0; i < steps; ++i) {
    if (done()) {
      return true;
    }
    step_1ms();
  }
  return done();
}

std::string SimulatedSaw::command(const std::string& line) {
  std::vector<std::uint8_t> bytes(line.begin(), line.end());
  bytes.push_back('\n');
  board_.operator_link().inject(bytes);
  for (int i = 0; i < 500; ++i) {
    step_1ms();
    if (!lines_.empty()) {
      std::string reply = lines_.front();
      lines_.erase(lines_.begin());
      return reply;
    }
  }
  return "(no reply)";
}

std::vector<std::string> SimulatedSaw::take_lines() {
  auto out = std::move(lines_);
  lines_.clear();
  return out;
}

std::vector<std::string> SimulatedSaw::take_telemetry() {
  std::vector<std::string> out(telemetry_.begin() + static_cast<long>(telemetry_taken_),
                               telemetry_.end());
  telemetry_taken_ = telemetry_.size();
  return out;
}

void SimulatedSaw::step_1ms() {
  board_.advance(hal::Duration::milliseconds(1));
  firmware_->background();
  for (std::uint8_t byte : board_.operator_link().take_output()) {
    if (byte != '\n') {
      partial_.push_back(static_cast<char>(byte));
      continue;
    }
    if (partial_.rfind("T ", 0) == 0) {
      if (!keep_all_telemetry_) {
        telemetry_.clear();
        telemetry_taken_ = 0;
      }
      telemetry_.push_back(partial_);
    } else {
      lines_.push_back(partial_);
    }
    partial_.clear();
  }
  if (hook_) {
    hook_();
  }
}

}  // namespace bench

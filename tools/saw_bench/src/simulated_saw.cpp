#include "bench/simulated_saw.hpp"

namespace bench {
namespace {
namespace sim = board::sim;
// The simulated board's wiring, in the PIL frame's bit order (board/mps2/board.hpp):
// the plant side of the wire. A host test checks the emulated board agrees.
constexpr hal::Polarity kWireInputPolarity[] = {
    sim::kEmergencyStopPolarity, sim::kDriveReadyPolarity,  sim::kAtLoadingPolarity,
    sim::kAtEntryPolarity,       sim::kLogFacePolarity,     sim::kTailPolarity,
    sim::kForwardLimitPolarity,  sim::kReverseLimitPolarity};
constexpr hal::Polarity kWireOutputPolarity[] = {sim::kDriveForwardPolarity,
                                                 sim::kDriveReversePolarity,
                                                 sim::kComputerSelectPolarity, sim::kAlarmPolarity};
}  // namespace

firmware::Scaling sim_scaling() {
  return {.saw_current = board::sim::kSawCurrentScaling,
          .tachometer = board::sim::kTachometerScaling,
          .armature_current = board::sim::kArmatureCurrentScaling,
          .drive_reference = board::sim::kDriveReferenceScaling};
}

SimulatedSaw::SimulatedSaw(const plant_sim::Scenario& scenario, const plant_sim::PlantConfig& plant,
                           Target target)
    : board_(scenario, plant), target_(std::move(target)) {
  if (!target_.qemu) {
    firmware_ = std::make_unique<firmware::Firmware>(io(), sim_scaling(), log_);
  }
  // The board, safe out of reset (backup selected), until the image's first answer.
  last_outputs_.state = static_cast<std::uint8_t>(firmware::CycleState::backup);
}

firmware::CycleState SimulatedSaw::state() const {
  return target_.qemu ? static_cast<firmware::CycleState>(last_outputs_.state)
                      : firmware_->status().state;
}

std::uint32_t SimulatedSaw::latched_faults() const {
  return target_.qemu ? last_outputs_.faults : firmware_->status().faults;
}

void SimulatedSaw::on_pil_tick(void* self) {
  static_cast<SimulatedSaw*>(self)->pil_tick();
}

// One lockstep tick: the pins as the firmware would read them now, the operator port's
// waiting bytes, and back the outputs, as the image's interrupt left them.
void SimulatedSaw::pil_tick() {
  namespace pil = board::mps2::pil;
  if (!link_error_.empty()) {
    return;
  }
  auto& b = board_;
  pil::TickPayload in;
  in.saw_current_counts = b.saw_current().read().value;
  in.tachometer_counts = b.tachometer().read().value;
  in.armature_current_counts = b.armature_current().read().value;
  hal::DigitalInput* const inputs[] = {
      &b.emergency_stop(),    &b.drive_ready(),   &b.at_loading(),    &b.at_entry(),
      &b.log_face_at_blade(), &b.tail_at_blade(), &b.forward_limit(), &b.reverse_limit()};
  for (unsigned i = 0; i < 8U; ++i) {
    const hal::Level level = hal::to_level(inputs[i]->state().value, kWireInputPolarity[i]);
    if (level == hal::Level::high) {
      in.input_levels = static_cast<std::uint8_t>(in.input_levels | (1U << i));
    }
  }
  in.link_length =
      static_cast<std::uint8_t>(b.operator_link().read(in.link, pil::kLinkBytesPerTick));
  pil::OutputsPayload out;
  if (!link_.exchange(in, out)) {
    link_error_ = link_.error();
    // What the drive sees of a board that stopped answering: its reset levels.
    b.reset_outputs();
    return;
  }
  b.drive_reference().write(out.drive_reference_counts);
  hal::DigitalOutput* const outputs[] = {&b.drive_forward(), &b.drive_reverse(),
                                         &b.computer_select(), &b.alarm()};
  for (unsigned i = 0; i < 4U; ++i) {
    const bool high = ((static_cast<unsigned>(out.output_levels) >> i) & 1U) != 0U;
    outputs[i]->set_state(
        hal::to_state(high ? hal::Level::high : hal::Level::low, kWireOutputPolarity[i]));
  }
  b.operator_link().write(out.link, out.link_length);
  const auto tick = static_cast<std::uint32_t>(costs_.speed_tick.size() + 1U);
  const auto state = static_cast<firmware::CycleState>(out.state);
  costs_.speed_tick.push_back({out.speed_tick_cost, tick, state});
  if ((out.flags & pil::kLoadTickRan) != 0U) {
    costs_.load_tick.push_back({out.load_tick_cost, tick, state});
  }
  last_outputs_ = out;
}

firmware::Io SimulatedSaw::io() {
  auto& b = board_;
  return {.saw_current = b.saw_current(),
          .tachometer = b.tachometer(),
          .armature_current = b.armature_current(),
          .drive_reference = b.drive_reference(),
          .drive_forward = b.drive_forward(),
          .drive_reverse = b.drive_reverse(),
          .computer_select = b.computer_select(),
          .alarm = b.alarm(),
          .emergency_stop = b.emergency_stop(),
          .drive_ready = b.drive_ready(),
          .at_loading = b.at_loading(),
          .at_entry = b.at_entry(),
          .log_face = b.log_face_at_blade(),
          .tail = b.tail_at_blade(),
          .forward_limit = b.forward_limit(),
          .reverse_limit = b.reverse_limit(),
          .clock = b.clock(),
          .speed_timer = b.speed_loop_timer(),
          .load_timer = b.load_loop_timer(),
          .link = b.operator_link(),
          .watchdog = b.watchdog(),
          .store = b.parameter_store()};
}

hal::Status SimulatedSaw::boot() {
  if (target_.qemu) {
    if (!link_.start(target_.qemu_options)) {
      link_error_ = link_.error();
      return hal::Status::unavailable;
    }
    const hal::Status status =
        board_.speed_loop_timer().start(sim::kSpeedLoopPeriod, {on_pil_tick, this});
    run_for_ms(100);
    return link_error_.empty() ? status : hal::Status::unavailable;
  }
  const hal::Status status = firmware_->start();
  run_for_ms(100);
  return status;
}

hal::Status SimulatedSaw::restart() {
  if (target_.qemu) {
    return hal::Status::unavailable;
  }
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
  if (firmware_) {
    firmware_->background();
  }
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

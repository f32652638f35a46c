#include "board/sim/sim_board.hpp"

namespace board::sim {
namespace {

bool active(hal::Level level, hal::Polarity wiring) {
  return hal::to_state(level, wiring) == hal::State::active;
}

}  // namespace

SimBoard::SimBoard(const plant_sim::Scenario& scenario, const plant_sim::PlantConfig& config)
    : plant_(scenario, config),
      saw_current_([this] { return plant_.measured(plant_sim::AnalogSignal::saw_current); },
                   kSawCurrentScaling),
      tachometer_([this] { return plant_.measured(plant_sim::AnalogSignal::tachometer); },
                  kTachometerScaling),
      armature_current_(
          [this] { return plant_.measured(plant_sim::AnalogSignal::armature_current); },
          kArmatureCurrentScaling),
      drive_reference_(kDriveReferenceScaling, clock_, events_),
      drive_forward_(Output::drive_forward, kDriveForwardPolarity, clock_, events_),
      drive_reverse_(Output::drive_reverse, kDriveReversePolarity, clock_, events_),
      computer_select_(Output::computer_select, kComputerSelectPolarity, clock_, events_),
      alarm_(Output::alarm, kAlarmPolarity, clock_, events_),
      emergency_stop_([this] { return plant_.sensors().emergency_stop; }, kEmergencyStopPolarity,
                      kEmergencyStopPolarity),
      drive_ready_([this] { return plant_.sensors().drive_ready; }, kDriveReadyPolarity,
                   kDriveReadyPolarity),
      at_loading_([this] { return plant_.sensors().position.at_loading; }, kAtLoadingPolarity,
                  kAtLoadingPolarity),
      at_entry_([this] { return plant_.sensors().position.at_entry; }, kAtEntryPolarity,
                kAtEntryPolarity),
      log_face_([this] { return plant_.sensors().position.log_face_at_blade; }, kLogFacePolarity,
                kLogFacePolarity),
      tail_([this] { return plant_.sensors().position.tail_at_blade; }, kTailPolarity,
            kTailPolarity),
      forward_limit_([this] { return plant_.sensors().position.forward_limit; },
                     kForwardLimitPolarity, kForwardLimitPolarity),
      reverse_limit_([this] { return plant_.sensors().position.reverse_limit; },
                     kReverseLimitPolarity, kReverseLimitPolarity),
      speed_timer_(kSpeedLoopPriority, clock_),
      load_timer_(kLoadLoopPriority, clock_),
      watchdog_(clock_) {
  reset_outputs();
}

void SimBoard::reset_outputs() {
  drive_forward_.reset(kOutputResetLevel);
  drive_reverse_.reset(kOutputResetLevel);
  computer_select_.reset(kOutputResetLevel);
  alarm_.reset(kOutputResetLevel);
  drive_reference_.reset();
}

plant_sim::ComputerCommands SimBoard::plant_commands() const {
  plant_sim::ComputerCommands c;
  c.drive_forward = active(drive_forward_.level(), kDriveForwardPolarity);
  c.drive_reverse = active(drive_reverse_.level(), kDriveReversePolarity);
  c.computer_selected = active(computer_select_.level(), kComputerSelectPolarity);
  c.alarm = active(alarm_.level(), kAlarmPolarity);
  c.current_reference_a = drive_reference_.physical();
  return c;
}

static_assert(kPlantStep == hal::Duration::microseconds(plant_sim::kStepUs),
              "the board's clock and the plant step together");

void SimBoard::advance(hal::Duration duration) {
  const std::int64_t steps = duration / kPlantStep;
  for (std::int64_t i = 0; i < steps; ++i) {
    plant_.command(plant_commands());
    plant_.step();
    clock_.advance(kPlantStep);
    watchdog_.check();
    // Interrupts at this instant, the higher priority first.
    // cppcheck-suppress constVariable ; the timers fire, so they cannot be const
    SimTimer* const by_priority[] = {&speed_timer_, &load_timer_};
    static_assert(kSpeedLoopPriority < kLoadLoopPriority, "the 5 ms timer goes first");
    for (SimTimer* timer : by_priority) {
      if (timer->due()) {
        timer->fire();
      }
    }
  }
}

}  // namespace board::sim

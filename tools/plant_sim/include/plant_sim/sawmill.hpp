// The virtual sawmill: one scenario's log on the carriage, the DC drive, the saw load,
// the analog backup and the sensors, stepped at a fixed 0.5 ms. Signals are in physical
// units; the simulated board turns them into counts and levels.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "plant_sim/current_transducer.hpp"
#include "plant_sim/drive.hpp"
#include "plant_sim/geometry.hpp"
#include "plant_sim/log_profile.hpp"
#include "plant_sim/saw_load.hpp"
#include "plant_sim/scenario.hpp"

namespace plant_sim {

// 0.5 ms: a tenth of the 5 ms control period and under a tenth of every plant time constant
// but the tachometer's RC filter, whose decay is exact (docs/plant.md).
inline constexpr std::int64_t kStepUs = 500;
inline constexpr double kStepS = static_cast<double>(kStepUs) * 1e-6;
inline constexpr double kMainsHz = 50.0;  // the saw motor's supply

struct AnalogBackupParameters {
  // The original analog speed regulator, a type-II PI on the same drive (docs/plant.md).
  double gain_a_per_rpm = 0.9;
  double integral_time_s = 0.07;
};

struct MeasurementParameters {
  double armature_current_noise_a = 0.2;
  double tach_ripple_fraction = 0.01;  // commutator ripple of the tachogenerator
  int tach_ripple_cycles_per_rev = 16;
  double tach_filter_s = 0.001;        // RC filter ahead of the ADC
  double phase_voltage_noise_v = 1.0;  // on each waveform sample, after the divider
};

struct PlantConfig {
  DriveParameters drive;
  CarriageGeometry geometry;
  AnalogBackupParameters backup;
  MeasurementParameters measurement;
};

// The computer's outputs as the plant sees them (logical, after the wiring).
struct ComputerCommands {
  bool drive_forward = false;
  bool drive_reverse = false;
  bool computer_selected = false;  // false: the analog backup drives
  bool alarm = false;
  double current_reference_a = 0.0;  // the speed PI's output, the current loop's reference
};

// The operator's side: the analog backup's controls and the emergency stop.
struct OperatorConsole {
  int backup_direction = 0;  // +1 forward, -1 reverse, 0 stop
  double backup_speed_rpm = 0.0;
  bool emergency_stop = false;
};

struct Sensors {
  bool emergency_stop = false;
  bool drive_ready = false;
  PositionSensors position;
};

// The saw current through its RMS transducer, the tachometer, the armature current; and
// the instantaneous phase current and phase voltage of the saw motor, for the waveform
// converter.
enum class AnalogSignal { saw_current, tachometer, armature_current, phase_current, phase_voltage };

// The true state, for traces and for judging a run; the firmware never sees it.
struct Truth {
  double time_s = 0.0;
  double position_m = 0.0;
  double cut_position_m = 0.0;
  double speed_rpm = 0.0;
  double feed_m_min = 0.0;
  double armature_current_a = 0.0;
  double load_current_a = 0.0;     // I_A: the stator current over this saw's true I0
  double stator_current_a = 0.0;   // RMS, before the transducer
  double no_load_current_a = 0.0;  // this saw's true I0
  double cut_load_a = 0.0;         // K_j(x) n: the cut's load in the scenario's amperes
  double kj_a_per_rpm = 0.0;       // K_j(x), 0 out of the wood
  double blade_speed_m_s = 0.0;
  bool in_wood = false;
  bool computer_in_control = false;
};

class Sawmill {
 public:
  explicit Sawmill(const Scenario& scenario, const PlantConfig& config = {});

  void command(const ComputerCommands& commands) { commands_ = commands; }
  OperatorConsole& console() { return console_; }
  CarriageDrive& drive() { return drive_; }
  const CarriageDrive& drive() const { return drive_; }

  // The operator rolls a new log onto the carriage (between cycles, at loading): its
  // profile and its mass replace the old one's.
  void load_log(const LogSpec& log);
  // The setworks moves the log to the plane of pass `pass` (LogProfile): what the carriage
  // carries, and so its moving mass, is what the passes before have left.
  void set_pass(std::size_t pass);

  void step();  // one fixed step of kStepS
  std::uint64_t step_index() const { return step_; }

  double measured(AnalogSignal signal) const;
  Sensors sensors() const;
  // Computed when asked: the plant's own step does not need it.
  const Truth& truth() const;
  // The phase current and voltage now, from the RMS values and the phase of the motor's
  // current (the first-order saw draws it in phase).
  double phase_current_a() const;
  double phase_voltage_v() const;
  const LogProfile& log() const { return log_; }
  const SawLoad& saw() const { return saw_; }
  const Scenario& scenario() const { return scenario_; }
  const PlantConfig& config() const { return config_; }
  double moving_mass_kg() const { return moving_mass_kg_; }

 private:
  DriveTerminals terminals();

  Scenario scenario_;
  PlantConfig config_;
  LogProfile log_;
  CarriageDrive drive_;
  ComputerCommands commands_;
  OperatorConsole console_;
  double moving_mass_kg_;
  static constexpr std::uint64_t kStepsPerSecond = 1000000 / kStepUs;
  static_assert(kStepsPerSecond * kStepUs == 1000000, "whole steps a second");

  SawLoad saw_;
  RmsTransducer current_transducer_;
  double mains_cos_ = 1.0;  // the mains angle 2 pi 50 t, as a unit phasor
  double mains_sin_ = 0.0;
  double mains_step_cos_ = std::cos(2.0 * std::numbers::pi * kMainsHz * kStepS);
  double mains_step_sin_ = std::sin(2.0 * std::numbers::pi * kMainsHz * kStepS);
  double cut_load_a_ = 0.0;
  double tach_filtered_rpm_ = 0.0;
  double backup_integral_a_ = 0.0;
  double tach_decay_ = 0.0;
  std::uint64_t step_ = 0;
  mutable Truth truth_;
};

}  // namespace plant_sim

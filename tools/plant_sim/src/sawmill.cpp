#include "plant_sim/sawmill.hpp"

#include <algorithm>
#include <cmath>

#include <numbers>

#include "plant_sim/noise.hpp"

namespace plant_sim {

namespace {

// The scenario's carriage over the plant's default one.
PlantConfig with_machine(PlantConfig config, const MachineSpec& machine) {
  config.drive.carriage.carriage_mass_kg =
      machine.carriage_mass_kg.value_or(config.drive.carriage.carriage_mass_kg);
  config.drive.carriage.rolling_resistance =
      machine.rolling_resistance.value_or(config.drive.carriage.rolling_resistance);
  return config;
}

}  // namespace

Sawmill::Sawmill(const Scenario& scenario, const PlantConfig& config)
    : scenario_(scenario),
      config_(with_machine(config, scenario.machine)),
      log_(scenario.log, scenario.saw.load_coefficient_a_per_rpm_cm),
      drive_(config_.drive),
      moving_mass_kg_(config_.drive.carriage.carriage_mass_kg +
                      log_.volume_m3() * config_.drive.carriage.wood_density_kg_m3),
      saw_(scenario.saw),
      current_transducer_(scenario.sensors, kStepS, kMainsHz, saw_.stator_current_a()) {
  const CarriageGeometry& g = config_.geometry;
  drive_.place(g.loading_position_m);
  tach_decay_ = std::exp(-kStepS / config_.measurement.tach_filter_s);

  drive_.set_end_stops(g.reverse_limit_m - g.end_stop_overtravel_m,
                       g.forward_limit_m(kMaxLogLengthM) + g.end_stop_overtravel_m);
}

void Sawmill::load_log(const LogSpec& log) {
  scenario_.log = log;
  log_ = LogProfile(log, scenario_.saw.load_coefficient_a_per_rpm_cm);
  moving_mass_kg_ = config_.drive.carriage.carriage_mass_kg +
                    log_.volume_m3() * config_.drive.carriage.wood_density_kg_m3;
}

void Sawmill::set_pass(std::size_t pass) {
  log_ = LogProfile(scenario_.log, scenario_.saw.load_coefficient_a_per_rpm_cm, pass);
  moving_mass_kg_ = config_.drive.carriage.carriage_mass_kg +
                    log_.volume_m3() * config_.drive.carriage.wood_density_kg_m3;
}

// The select relay: the computer's reference and direction, or the analog backup's.
DriveTerminals Sawmill::terminals() {
  const CarriageGeometry& g = config_.geometry;
  const double p = drive_.state().position_m;
  DriveTerminals t;
  t.forward_limit = p >= g.forward_limit_m(kMaxLogLengthM);
  t.reverse_limit = p <= g.reverse_limit_m;
  t.emergency_stop = console_.emergency_stop;
  const double speed = drive_.state().speed_rpm;
  const AnalogBackupParameters& b = config_.backup;
  const double setpoint = console_.backup_speed_rpm * console_.backup_direction;
  const double limit = config_.drive.converter.current_limit_a;
  if (commands_.computer_selected) {
    t.run_forward = commands_.drive_forward;
    t.run_reverse = commands_.drive_reverse;
    t.current_reference_a = commands_.current_reference_a;
    // Tracking: while the computer drives, the analog regulator's integrator follows,
    // so handing back to it causes no step in the reference.
    backup_integral_a_ = commands_.current_reference_a - b.gain_a_per_rpm * (setpoint - speed);
    return t;
  }
  t.run_forward = console_.backup_direction > 0;
  t.run_reverse = console_.backup_direction < 0;
  const double error = setpoint - speed;
  const double unclamped = b.gain_a_per_rpm * error + backup_integral_a_;
  t.current_reference_a = std::clamp(unclamped, -limit, limit);
  if (unclamped == t.current_reference_a) {  // integrate only off the limits
    backup_integral_a_ += kStepS * b.gain_a_per_rpm * error / b.integral_time_s;
  }
  return t;
}

void Sawmill::step() {
  const DriveTerminals t = terminals();
  const double x = config_.geometry.cut_position_m(drive_.state().position_m);
  const double kj = log_.kj_a_per_rpm(x);
  const bool feeding_into_wood = log_.in_wood(x) && drive_.state().speed_rpm > 0.0;
  // The cutting resistance comes with the cut itself; the in-model law ties it to its
  // lagging current, as the bench did before the motor was modelled.
  const double resisting_a =
      saw_.induction() ? cut_load_a_ : saw_.stator_current_a() - saw_.no_load_current_a();
  const double cutting_force_n =
      feeding_into_wood ? config_.drive.carriage.feed_force_n_per_a * resisting_a : 0.0;
  drive_.step(kStepS, t, cutting_force_n, moving_mass_kg_);

  // The saw does not cut when the carriage backs up, so only forward feed loads it.
  const double n = drive_.state().speed_rpm;
  cut_load_a_ = kj * std::max(n, 0.0);
  saw_.step(kStepS, cut_load_a_);
  current_transducer_.step(saw_.stator_current_a());
  // The mains angle as a unit phasor, turned a step at a time: the waveform converter
  // samples it every step, and library sines every step would cost more than the motor.
  const double c = mains_cos_ * mains_step_cos_ - mains_sin_ * mains_step_sin_;
  mains_sin_ = mains_sin_ * mains_step_cos_ + mains_cos_ * mains_step_sin_;
  mains_cos_ = c;
  // The tachogenerator's mean through the RC filter ahead of the ADC; its commutator
  // ripple is added where the ADC samples it (measured()).
  tach_filtered_rpm_ = n + (tach_filtered_rpm_ - n) * tach_decay_;

  ++step_;
  if (step_ % kStepsPerSecond == 0) {
    // Whole cycles of mains a second: the phasor is back at 0 exactly, rounding gone.
    mains_cos_ = 1.0;
    mains_sin_ = 0.0;
  }
}

const Truth& Sawmill::truth() const {
  const DriveState& d = drive_.state();
  truth_.time_s = static_cast<double>(step_) * kStepS;
  truth_.position_m = d.position_m;
  truth_.cut_position_m = config_.geometry.cut_position_m(d.position_m);
  truth_.speed_rpm = d.speed_rpm;
  truth_.feed_m_min = d.speed_rpm * config_.drive.carriage.feed_per_rpm_m_s * 60.0;
  truth_.armature_current_a = d.armature_current_a;
  truth_.stator_current_a = saw_.stator_current_a();
  truth_.no_load_current_a = saw_.no_load_current_a();
  truth_.load_current_a = truth_.stator_current_a - truth_.no_load_current_a;
  truth_.cut_load_a = cut_load_a_;
  truth_.blade_speed_m_s = saw_.blade_speed_m_s();
  truth_.kj_a_per_rpm = log_.kj_a_per_rpm(truth_.cut_position_m);
  truth_.in_wood = log_.in_wood(truth_.cut_position_m);
  truth_.computer_in_control = commands_.computer_selected;
  return truth_;
}

double Sawmill::measured(AnalogSignal signal) const {
  const std::uint64_t seed = scenario_.sensors.seed;
  switch (signal) {
    case AnalogSignal::saw_current:
      return current_transducer_.reading_a(
                 static_cast<double>(step_) * kStepS,
                 std::atan2(saw_.reactive_current_a(), saw_.active_current_a())) +
             scenario_.sensors.current_noise_a * gaussian(seed, NoiseChannel::saw_current, step_);
    case AnalogSignal::tachometer: {
      // Ripple of a fraction r at N cycles per turn, through the filter 1/(tau s + 1):
      // amplitude r |n| / sqrt(1 + (w tau)^2), lagging by atan(w tau), w = N |dtheta/dt|.
      const MeasurementParameters& m = config_.measurement;
      const double n = drive_.state().speed_rpm;
      const double w = m.tach_ripple_cycles_per_rev * std::abs(n) * 2.0 * std::numbers::pi / 60.0;
      const double wt = w * m.tach_filter_s;
      const double ripple =
          m.tach_ripple_fraction * n / std::sqrt(1.0 + wt * wt) *
          std::sin(m.tach_ripple_cycles_per_rev * drive_.state().shaft_angle_rad - std::atan(wt));
      const SensorSpec& e = scenario_.sensors;
      return (1.0 + e.tach_gain_error) * (tach_filtered_rpm_ + ripple) +
             e.tach_noise_rpm * gaussian(seed, NoiseChannel::tachometer, step_);
    }
    case AnalogSignal::phase_current:
      return phase_current_a() + scenario_.sensors.current_noise_a *
                                     gaussian_fast(seed, NoiseChannel::phase_current, step_);
    case AnalogSignal::phase_voltage:
      return phase_voltage_v() + config_.measurement.phase_voltage_noise_v *
                                     gaussian_fast(seed, NoiseChannel::phase_voltage, step_);
    case AnalogSignal::armature_current:
      return drive_.state().armature_current_a +
             config_.measurement.armature_current_noise_a *
                 gaussian(seed, NoiseChannel::armature_current, step_);
  }
  return 0.0;
}

double Sawmill::phase_voltage_v() const {
  return std::numbers::sqrt2 * saw_.phase_voltage_v() * mains_sin_;
}

double Sawmill::phase_current_a() const {
  return std::numbers::sqrt2 *
         (saw_.active_current_a() * mains_sin_ - saw_.reactive_current_a() * mains_cos_);
}

Sensors Sawmill::sensors() const {
  Sensors s;
  s.emergency_stop = console_.emergency_stop;
  DriveTerminals t;
  t.emergency_stop = console_.emergency_stop;
  s.drive_ready = drive_.ready(t);
  s.position = position_sensors(config_.geometry, drive_.state().position_m, scenario_.log.length_m,
                                kMaxLogLengthM);
  return s;
}

}  // namespace plant_sim

#include "plant_sim/sawmill.hpp"

#include <algorithm>
#include <cmath>

#include "plant_sim/noise.hpp"

namespace plant_sim {

Sawmill::Sawmill(const Scenario& scenario, const PlantConfig& config)
    : scenario_(scenario),
      config_(config),
      log_(scenario.log, scenario.saw.load_coefficient_a_per_rpm_cm),
      drive_(config.drive),
      moving_mass_kg_(config.drive.carriage.carriage_mass_kg +
                      log_.volume_m3() * config.drive.carriage.wood_density_kg_m3) {
  const CarriageGeometry& g = config_.geometry;
  drive_.place(g.loading_position_m);
  drive_.set_end_stops(g.reverse_limit_m - g.end_stop_overtravel_m,
                       g.forward_limit_m(kMaxLogLengthM) + g.end_stop_overtravel_m);
  update_truth();
}

// The select relay: the computer's reference and direction, or the analog backup's.
DriveTerminals Sawmill::terminals() {
  const PositionSensors position = sensors().position;
  DriveTerminals t;
  t.forward_limit = position.forward_limit;
  t.reverse_limit = position.reverse_limit;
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
  const double cutting_force_n =
      feeding_into_wood ? config_.drive.carriage.feed_force_n_per_a * load_current_a_ : 0.0;
  drive_.step(kStepS, t, cutting_force_n, moving_mass_kg_);

  // T_j dI_A/dt + I_A = K_j(x) n, exact for the value held over the step. The saw does
  // not cut when the carriage backs up, so only forward feed loads it.
  const double n = drive_.state().speed_rpm;
  const double target = kj * std::max(n, 0.0);
  const double decay = std::exp(-kStepS / scenario_.saw.load_time_constant_s);
  load_current_a_ = target + (load_current_a_ - target) * decay;

  // Tachogenerator with commutator ripple, through the RC filter ahead of the ADC.
  const MeasurementParameters& m = config_.measurement;
  const double ripple = 1.0 + m.tach_ripple_fraction * std::sin(m.tach_ripple_cycles_per_rev *
                                                                drive_.state().shaft_angle_rad);
  const double tach_decay = std::exp(-kStepS / m.tach_filter_s);
  tach_filtered_rpm_ = n * ripple + (tach_filtered_rpm_ - n * ripple) * tach_decay;

  ++step_;
  update_truth();
}

void Sawmill::update_truth() {
  const DriveState& d = drive_.state();
  truth_.time_s = static_cast<double>(step_) * kStepS;
  truth_.position_m = d.position_m;
  truth_.cut_position_m = config_.geometry.cut_position_m(d.position_m);
  truth_.speed_rpm = d.speed_rpm;
  truth_.feed_m_min = d.speed_rpm * config_.drive.carriage.feed_per_rpm_m_s * 60.0;
  truth_.armature_current_a = d.armature_current_a;
  truth_.load_current_a = load_current_a_;
  truth_.kj_a_per_rpm = log_.kj_a_per_rpm(truth_.cut_position_m);
  truth_.in_wood = log_.in_wood(truth_.cut_position_m);
  truth_.computer_in_control = commands_.computer_selected;
}

double Sawmill::measured(AnalogSignal signal) const {
  const std::uint64_t seed = scenario_.sensors.seed;
  switch (signal) {
    case AnalogSignal::saw_current:
      return scenario_.saw.no_load_current_a + load_current_a_ +
             scenario_.sensors.current_noise_a * gaussian(seed, NoiseChannel::saw_current, step_);
    case AnalogSignal::tachometer:
      return tach_filtered_rpm_;
    case AnalogSignal::armature_current:
      return drive_.state().armature_current_a +
             config_.measurement.armature_current_noise_a *
                 gaussian(seed, NoiseChannel::armature_current, step_);
  }
  return 0.0;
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

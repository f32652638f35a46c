#include "plant_sim/saw_load.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant_sim/monotone_root.hpp"

namespace plant_sim {

SawMotorRating rating_of(const SawSpec& s) {
  SawMotorRating r;
  r.line_voltage_v = s.line_voltage_v;
  r.rated_output_w = s.rated_output_w;
  r.rated_current_a = s.rated_current_a;
  r.rated_speed_rpm = s.rated_speed_rpm;
  r.no_load_current_a = s.no_load_current_a;
  return r;
}
namespace {

bool same(const SawMotorRating& a, const SawMotorRating& b) {
  return a.line_voltage_v == b.line_voltage_v && a.frequency_hz == b.frequency_hz &&
         a.pole_pairs == b.pole_pairs && a.rated_output_w == b.rated_output_w &&
         a.rated_current_a == b.rated_current_a && a.rated_speed_rpm == b.rated_speed_rpm &&
         a.no_load_current_a == b.no_load_current_a &&
         a.stator_resistance_ohm == b.stator_resistance_ohm && a.core_loss_w == b.core_loss_w &&
         a.idle_mechanical_loss_w == b.idle_mechanical_loss_w;
}

// A population fits the same nameplate thousands of times: the last fit is kept, per
// thread, so that runs on several threads need no lock.
SawMotorCircuit fitted(const SawMotorRating& r) {
  thread_local SawMotorRating last_rating{};
  thread_local SawMotorCircuit last_circuit{};
  thread_local bool have = false;
  if (!have || !same(r, last_rating)) {
    SawMotorCircuit c{};
    if (!fit_saw_motor(r, c)) {
      throw std::invalid_argument("the saw motor's nameplate cannot be met by its circuit");
    }
    last_rating = r;
    last_circuit = c;
    have = true;
  }
  return last_circuit;
}

// The cutting power that loads the motor to this stator current: the current rises with
// the power on the stable side of the torque curve.
double power_for_current_w(const SawMotor& m, double stator_a, double high_w) {
  return solve_monotone([&m](double w) { return m.steady(w).stator_current_a; }, stator_a, 0.0,
                        high_w, true);
}

}  // namespace

SawLoad::SawLoad(const SawSpec& saw, const SawWheels& wheels) : saw_(saw), wheels_(wheels) {
  if (saw.model == SawModel::first_order) {
    no_load_current_a_ = stator_current_a_ = active_current_a_ = saw.no_load_current_a;
    phase_voltage_v_ = saw.line_voltage_v / std::sqrt(3.0);
    return;
  }
  const SawMotorCircuit circuit = fitted(rating_of(saw));
  const SawMotor probe(circuit, 1.0);
  const double rated_w = power_for_current_w(probe, saw.rated_current_a, 2.0 * saw.rated_output_w);
  cutting_w_per_a_ = saw.cutting_w_per_a > 0.0
                         ? saw.cutting_w_per_a
                         : rated_w / (saw.rated_current_a - saw.no_load_current_a);
  // The wheels' inertia is given as the lag it makes at the rating: J over the slope of
  // the torque-speed curve there.
  motor_.emplace(circuit, saw.load_time_constant_s * probe.torque_slope_nm_s(rated_w));
  no_load_current_a_ = motor_->steady(0.0).stator_current_a;
  phase_voltage_v_ = circuit.phase_voltage_v;
  const double rated_rad_s = saw.rated_speed_rpm * 2.0 * std::numbers::pi / 60.0;
  belt_ratio_ = rated_rad_s / (2.0 * wheels.blade_speed_m_s / wheels.wheel_diameter_m);
  const MotorPoint& p = motor_->point();
  stator_current_a_ = p.stator_current_a;
  active_current_a_ = p.active_current_a;
  reactive_current_a_ = p.reactive_current_a;
}

double SawLoad::blade_speed_m_s() const {
  if (!motor_) {
    return wheels_.blade_speed_m_s;
  }
  return motor_->speed_rad_s() / belt_ratio_ * 0.5 * wheels_.wheel_diameter_m;
}

// Once per wheel turn, the eccentric wheel swings the blade's tension and the cut; once
// per blade turn the weld passes the guides.
double SawLoad::ripple_torque_nm(double dt_s, double load_torque_nm) {
  // The wheel's angle as a unit phasor turned by each step's small angle (a few mrad):
  // two series terms are exact to 1e-12, and the length is restored each step.
  const double a = motor_->speed_rad_s() / belt_ratio_ * dt_s;
  const double cos_a = 1.0 - 0.5 * a * a;
  const double sin_a = a * (1.0 - a * a / 6.0);
  const double c = wheel_cos_ * cos_a - wheel_sin_ * sin_a;
  const double s = wheel_sin_ * cos_a + wheel_cos_ * sin_a;
  const double length = 1.5 - 0.5 * (c * c + s * s);  // one Newton step towards 1
  wheel_cos_ = c * length;
  wheel_sin_ = s * length;
  blade_travel_m_ += blade_speed_m_s() * dt_s;
  if (blade_travel_m_ >= wheels_.blade_length_m) {
    blade_travel_m_ -= wheels_.blade_length_m;
  }
  const bool weld_at_guides = blade_travel_m_ < wheels_.weld_time_s * wheels_.blade_speed_m_s;
  return load_torque_nm *
         (saw_.ripple_fraction * wheel_sin_ + (weld_at_guides ? wheels_.weld_fraction : 0.0));
}

void SawLoad::step(double dt_s, double cut_a) {
  const double load_a = std::max(cut_a, 0.0);
  if (!motor_) {
    // T_j dI_A/dt + I_A = K_j n, exact for the value held over the step.
    if (dt_s != first_order_dt_s_) {
      first_order_decay_ = std::exp(-dt_s / saw_.load_time_constant_s);
      first_order_dt_s_ = dt_s;
    }
    first_order_a_ = load_a + (first_order_a_ - load_a) * first_order_decay_;
    stator_current_a_ = active_current_a_ = saw_.no_load_current_a + first_order_a_;
    return;
  }
  const double power_w = cutting_w_per_a_ * load_a;
  const double speed = motor_->speed_rad_s();
  const double load_nm = idle_torque_nm(motor_->circuit(), speed) + power_w / speed;
  motor_->step(dt_s, power_w, ripple_torque_nm(dt_s, load_nm));
  const MotorPoint& p = motor_->point();
  stator_current_a_ = p.stator_current_a;
  active_current_a_ = p.active_current_a;
  reactive_current_a_ = p.reactive_current_a;
}

double SawLoad::steady_current_a(double cut_a) const {
  if (!motor_) {
    return saw_.no_load_current_a + cut_a;
  }
  return motor_->steady(cutting_w_per_a_ * std::max(cut_a, 0.0)).stator_current_a;
}

double SawLoad::steady_active_a(double cut_a) const {
  if (!motor_) {
    return steady_current_a(cut_a);
  }
  return motor_->steady(cutting_w_per_a_ * std::max(cut_a, 0.0)).active_current_a;
}

double SawLoad::cut_for_current_a(double stator_a) const {
  if (!motor_) {
    return stator_a - saw_.no_load_current_a;
  }
  return power_for_current_w(*motor_, stator_a, 3.0 * saw_.rated_output_w) / cutting_w_per_a_;
}

}  // namespace plant_sim

#include "plant_sim/drive.hpp"

#include <algorithm>
#include <cmath>

namespace plant_sim {
namespace {

constexpr double kGravity = 9.81;
constexpr double kRpmPerRadPerS = 60.0 / (2.0 * std::numbers::pi);
constexpr double kStandstillRpm = 0.5;  // below this a quick stop is complete

double sign(double v) {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

}  // namespace

// The drive's own logic between its terminals and its current loop.
double CarriageDrive::current_reference(const DriveTerminals& t) {
  const bool both = t.run_forward && t.run_reverse;
  if (both && !both_previous_) {
    ++both_directions_events_;  // the contactor interlock refuses; counted for the tests
  }
  both_previous_ = both;
  const bool forward = t.run_forward && !both;
  const bool reverse = t.run_reverse && !both;
  const double n = s_.speed_rpm;
  const double limit = p_.converter.current_limit_a;

  // Quick stop: emergency stop, loss of readiness, or running into a travel limit.
  // The drive brakes at its current limit to standstill, then blocks its pulses.
  const bool into_limit =
      (n > kStandstillRpm && t.forward_limit) || (n < -kStandstillRpm && t.reverse_limit);
  if (!ready(t) || into_limit || s_.quick_stopping) {
    s_.quick_stopping = std::abs(n) > kStandstillRpm;
    s_.enabled = s_.quick_stopping;
    return s_.quick_stopping ? -sign(n) * limit : 0.0;
  }
  s_.enabled = forward || reverse;
  if (!s_.enabled) {
    return 0.0;  // pulses blocked: the current dies away and the carriage coasts
  }
  double reference = std::clamp(t.current_reference_a, -limit, limit);
  // Direction enables: torque that would drive the carriage against the selected
  // direction, or further into a travel limit, is blocked. Braking is always allowed.
  if (forward) {
    if (n <= 0.0) {
      reference = std::max(reference, 0.0);
    }
    if (t.forward_limit) {
      reference = std::min(reference, 0.0);
    }
  } else {
    if (n >= 0.0) {
      reference = std::min(reference, 0.0);
    }
    if (t.reverse_limit) {
      reference = std::max(reference, 0.0);
    }
  }
  return reference;
}

// Current loop as the paper gives it, a lag of 2 T_DS, as long as the bridge can supply
// the voltage R i + L di/dt + e; beyond that di/dt is what the voltage limit allows.
void CarriageDrive::step_current(double dt_s, double reference_a) {
  const MotorParameters& m = p_.motor;
  const double i = s_.armature_current_a;
  const double emf = m.emf_v_per_rpm() * s_.speed_rpm;
  // The decay over a step is a constant of the step size: computed once.
  if (dt_s != decay_dt_s_) {
    decay_dt_s_ = dt_s;
    current_decay_ = std::exp(-dt_s / p_.converter.current_loop_lag_s);
  }
  const double decay = current_decay_;
  double next = reference_a + (i - reference_a) * decay;
  const double wanted_v =
      m.armature_resistance_ohm * i + m.armature_inductance_h * (next - i) / dt_s + emf;
  const double v_max = p_.converter.max_voltage_v;
  if (s_.enabled && std::abs(wanted_v) > v_max) {
    const double v = std::copysign(v_max, wanted_v);
    next = i + dt_s * (v - m.armature_resistance_ohm * i - emf) / m.armature_inductance_h;
  }
  if (!s_.enabled) {
    // Pulses blocked: the bridge cannot drive current against the EMF; it decays to zero
    // through the freewheeling path and never reverses.
    next = (i > 0.0) ? std::max(0.0, next) : std::min(0.0, next);
  }
  s_.armature_current_a = next;
  s_.armature_voltage_v =
      s_.enabled ? std::clamp(wanted_v, -v_max, v_max) : emf;  // open circuit: the EMF
}

double DriveParameters::shaft_inertia_kg_m2(double moving_mass_kg) const {
  const double radius = carriage.effective_radius_m();
  return motor.rotor_inertia_kg_m2 + carriage.gear_inertia_kg_m2 + moving_mass_kg * radius * radius;
}

double DriveParameters::resisting_torque_nm(double moving_mass_kg, double cutting_force_n) const {
  const double radius = carriage.effective_radius_m();
  const double rolling_torque = carriage.rolling_resistance * moving_mass_kg * kGravity * radius;
  return rolling_torque + cutting_force_n * radius;
}

void CarriageDrive::step_mechanics(double dt_s, double cutting_force_n, double moving_mass_kg,
                                   bool forward, bool reverse) {
  const CarriageParameters& c = p_.carriage;
  const double radius = c.effective_radius_m();
  const double inertia = p_.shaft_inertia_kg_m2(moving_mass_kg);
  const double motor_torque = p_.motor.torque_nm_per_a() * s_.armature_current_a;
  const double rolling_torque = c.rolling_resistance * moving_mass_kg * kGravity * radius;
  const double n = s_.speed_rpm;
  const double resisting = p_.resisting_torque_nm(moving_mass_kg, cutting_force_n);
  if (n == 0.0) {
    const double breakaway = c.breakaway_ratio * rolling_torque + cutting_force_n * radius;
    // The direction enables do not let the drive start the carriage against the
    // selected direction (a residual braking current as it stops, say).
    const bool blocked = (motor_torque > 0.0 && !forward) || (motor_torque < 0.0 && !reverse);
    if (std::abs(motor_torque) <= breakaway || blocked) {
      return;  // held by static friction (or by the direction enables)
    }
    const double net = motor_torque - sign(motor_torque) * resisting;
    s_.speed_rpm = dt_s * net / inertia * kRpmPerRadPerS;
  } else {
    const double net = motor_torque - sign(n) * resisting - c.viscous_nm_per_rpm * n;
    const double next = n + dt_s * net / inertia * kRpmPerRadPerS;
    // Friction cannot reverse the motion: crossing zero means stopping this step.
    s_.speed_rpm = (sign(next) != sign(n)) ? 0.0 : next;
  }
  s_.position_m += dt_s * s_.speed_rpm * c.feed_per_rpm_m_s;
  s_.shaft_angle_rad += dt_s * s_.speed_rpm / kRpmPerRadPerS;
  if (s_.position_m > forward_stop_m_ || s_.position_m < reverse_stop_m_) {
    s_.position_m = std::clamp(s_.position_m, reverse_stop_m_, forward_stop_m_);
    s_.speed_rpm = 0.0;
    ++end_stop_hits_;
  }
}

void CarriageDrive::step(double dt_s, const DriveTerminals& terminals, double cutting_force_n,
                         double moving_mass_kg) {
  const double reference = current_reference(terminals);
  step_current(dt_s, reference);
  const bool both = terminals.run_forward && terminals.run_reverse;
  step_mechanics(dt_s, cutting_force_n, moving_mass_kg,
                 (terminals.run_forward && !both) || s_.quick_stopping,
                 (terminals.run_reverse && !both) || s_.quick_stopping);
}

}  // namespace plant_sim

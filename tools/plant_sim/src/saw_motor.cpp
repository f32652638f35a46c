#include "plant_sim/saw_motor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant_sim/monotone_root.hpp"

namespace plant_sim {
namespace {

// Complex arithmetic by hand: std::complex division goes through a library call that
// costs more than the rest of the plant's step.
struct Cx {
  double re;
  double im;
};
Cx operator+(Cx a, Cx b) {
  return {a.re + b.re, a.im + b.im};
}
Cx operator*(Cx a, Cx b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
Cx inverse(Cx a) {
  const double m = a.re * a.re + a.im * a.im;
  return {a.re / m, -a.im / m};
}
double norm(Cx a) {
  return a.re * a.re + a.im * a.im;
}

// The rotor resistance at which this slip gives the most torque. The air-gap power is
// |I2|^2 r2/s behind the stator's Thevenin impedance Z, so it peaks where r2/s equals
// |Z + j x2|: above it the torque falls as r2 grows, and that is the branch on which a
// rated slip below the breakdown slip lies.
double peak_torque_r2_ohm(const SawMotorCircuit& c, double slip) {
  const Cx thevenin = inverse(inverse({c.r1_ohm, c.x1_ohm}) + Cx{1.0 / c.rc_ohm, -1.0 / c.xm_ohm});
  return slip * std::sqrt(norm(thevenin + Cx{0.0, c.x2_ohm}));
}

// The slip at which the motor carries its idling losses and this cutting power, on the
// stable branch below s_max (s_max itself if even that cannot carry them). The load's
// torque rises as the speed falls, but slower than the motor's.
double slip_for_load(const SawMotorCircuit& c, double cutting_power_w, double s_max) {
  const auto gap = [&c, cutting_power_w](double s) {
    const double speed = (1.0 - s) * c.synchronous_rad_s;
    return operating_point(c, s).torque_nm - idle_torque_nm(c, speed) - cutting_power_w / speed;
  };
  return solve_monotone(gap, 0.0, 0.0, s_max, true);
}

double idle_slip(const SawMotorCircuit& c) {
  return slip_for_load(c, 0.0, 0.05);
}

}  // namespace

// Admittance form, so that zero slip (no rotor current) needs no special case.
MotorPoint operating_point(const SawMotorCircuit& c, double slip) {
  const Cx rotor = inverse({c.r2_ohm, slip * c.x2_ohm});
  const Cx y2 = {slip * rotor.re, slip * rotor.im};
  const Cx parallel = inverse(Cx{1.0 / c.rc_ohm, -1.0 / c.xm_ohm} + y2);
  const Cx total = Cx{c.r1_ohm, c.x1_ohm} + parallel;
  const Cx i1 = inverse(total) * Cx{c.phase_voltage_v, 0.0};
  const Cx e = i1 * parallel;
  const double rotor_power_w = 3.0 * norm(e) * norm(y2) * c.r2_ohm / (slip == 0.0 ? 1.0 : slip);
  MotorPoint p{};
  p.stator_current_a = std::sqrt(norm(i1));
  p.active_current_a = i1.re;
  p.reactive_current_a = -i1.im;
  p.torque_nm = slip == 0.0 ? 0.0 : rotor_power_w / c.synchronous_rad_s;
  p.input_power_w = 3.0 * c.phase_voltage_v * i1.re;
  return p;
}

double idle_torque_nm(const SawMotorCircuit& c, double speed_rad_s) {
  const double ratio = speed_rad_s / c.synchronous_rad_s;
  return c.idle_loss_w / c.synchronous_rad_s * ratio * ratio;
}

// The slip of the largest torque: the end of the stable branch.
double breakdown_slip(const SawMotorCircuit& c) {
  double low = 1e-4;
  double high = 1.0;
  for (int i = 0; i < 80; ++i) {
    const double a = low + (high - low) / 3.0;
    const double b = high - (high - low) / 3.0;
    if (operating_point(c, a).torque_nm < operating_point(c, b).torque_nm) {
      low = a;
    } else {
      high = b;
    }
  }
  return 0.5 * (low + high);
}

bool fit_saw_motor(const SawMotorRating& r, SawMotorCircuit& c) {
  c.phase_voltage_v = r.line_voltage_v / std::sqrt(3.0);
  c.synchronous_rad_s = 2.0 * std::numbers::pi * r.frequency_hz / r.pole_pairs;
  const double rated_rad_s = r.rated_speed_rpm * 2.0 * std::numbers::pi / 60.0;
  const double s_rated = 1.0 - rated_rad_s / c.synchronous_rad_s;
  const double rated_torque_nm = r.rated_output_w / rated_rad_s;
  c.r1_ohm = r.stator_resistance_ohm;
  c.rc_ohm = 3.0 * c.phase_voltage_v * c.phase_voltage_v / r.core_loss_w;
  c.idle_loss_w = r.idle_mechanical_loss_w;
  c.xm_ohm = c.phase_voltage_v / r.no_load_current_a;
  c.x1_ohm = c.x2_ohm = 0.05 * c.phase_voltage_v / r.rated_current_a;
  c.r2_ohm = s_rated * c.phase_voltage_v / r.rated_current_a;
  if (!(s_rated > 0.0) || !(r.rated_current_a > r.no_load_current_a)) {
    return false;
  }
  // Rotor resistance sets the rated slip at the rated torque, magnetising reactance the
  // idle current, leakage the rated current (through the reactive current it adds under
  // load). Each is a monotone one-dimensional fit (the rotor resistance's on the stable
  // side of the torque's peak); leakage is fitted with the rotor
  // resistance refitted at each trial, since at a fixed slip more leakage means less
  // current, but at a fixed torque more.
  const auto fit_r2 = [&](SawMotorCircuit& t) {
    t.r2_ohm = solve_monotone(
        [&](double r2) {
          SawMotorCircuit u = t;
          u.r2_ohm = r2;
          return operating_point(u, s_rated).torque_nm;
        },
        rated_torque_nm, peak_torque_r2_ohm(t, s_rated), 5.0, false);
  };
  // Leakage is searched over what motors have, 0.01 to 0.25 per unit each: beyond it the
  // rotor resistance can no longer make the rated torque at the rated slip, and the
  // current stops rising with the leakage.
  const double base_ohm = c.phase_voltage_v / r.rated_current_a;
  for (int pass = 0; pass < 12; ++pass) {
    c.xm_ohm = solve_monotone(
        [&](double xm) {
          SawMotorCircuit t = c;
          t.xm_ohm = xm;
          return operating_point(t, idle_slip(t)).stator_current_a;
        },
        r.no_load_current_a, 1.0, 500.0, false);
    c.x1_ohm = c.x2_ohm = solve_monotone(
        [&](double x) {
          SawMotorCircuit t = c;
          t.x1_ohm = t.x2_ohm = x;
          fit_r2(t);
          return operating_point(t, s_rated).stator_current_a;
        },
        r.rated_current_a, 0.01 * base_ohm, 0.25 * base_ohm, true);
    fit_r2(c);
  }
  const double rated_error = operating_point(c, s_rated).stator_current_a / r.rated_current_a - 1.0;
  const double idle_error =
      operating_point(c, idle_slip(c)).stator_current_a / r.no_load_current_a - 1.0;
  const double torque_error = operating_point(c, s_rated).torque_nm / rated_torque_nm - 1.0;
  return std::abs(rated_error) < 1e-4 && std::abs(idle_error) < 1e-4 &&
         std::abs(torque_error) < 1e-4;
}

SawMotor::SawMotor(const SawMotorCircuit& circuit, double inertia_kg_m2)
    : circuit_(circuit),
      inertia_kg_m2_(inertia_kg_m2),
      breakdown_slip_(breakdown_slip(circuit)),
      speed_rad_s_((1.0 - idle_slip(circuit)) * circuit.synchronous_rad_s),
      point_(operating_point(circuit, slip())) {
  table_step_ = (breakdown_slip_ - kTableLowSlip) / kTableIntervals;
  for (int i = 0; i <= kTableIntervals; ++i) {
    table_[static_cast<std::size_t>(i)] = operating_point(circuit, kTableLowSlip + i * table_step_);
  }
}

MotorPoint SawMotor::at_slip(double slip) const {
  const double position = (slip - kTableLowSlip) / table_step_;
  if (!(position >= 0.0 && position < kTableIntervals)) {
    return operating_point(circuit_, slip);
  }
  const auto i = static_cast<std::size_t>(position);
  const double f = position - static_cast<double>(i);
  const MotorPoint& a = table_[i];
  const MotorPoint& b = table_[i + 1];
  const auto mix = [f](double x, double y) { return x + (y - x) * f; };
  return {mix(a.stator_current_a, b.stator_current_a), mix(a.active_current_a, b.active_current_a),
          mix(a.reactive_current_a, b.reactive_current_a), mix(a.torque_nm, b.torque_nm),
          mix(a.input_power_w, b.input_power_w)};
}

double SawMotor::slip() const {
  return 1.0 - speed_rad_s_ / circuit_.synchronous_rad_s;
}

void SawMotor::step(double dt_s, double cutting_power_w, double ripple_torque_nm) {
  point_ = at_slip(slip());
  // The cut takes power, not torque: specific cutting energy times the wood removed,
  // whatever the blade's speed (docs/plant.md), so its torque rises as the blade droops.
  const double speed = std::max(speed_rad_s_, 0.05 * circuit_.synchronous_rad_s);
  const double load_nm =
      idle_torque_nm(circuit_, speed_rad_s_) + cutting_power_w / speed + ripple_torque_nm;
  speed_rad_s_ += dt_s * (point_.torque_nm - load_nm) / inertia_kg_m2_;
}

MotorPoint SawMotor::steady(double cutting_power_w) const {
  return at_slip(steady_slip(cutting_power_w));
}

// As slip_for_load, on the table: the bench asks for thousands of steady points a run.
double SawMotor::steady_slip(double cutting_power_w) const {
  const auto gap = [this, cutting_power_w](double s) {
    const double speed = (1.0 - s) * circuit_.synchronous_rad_s;
    return at_slip(s).torque_nm - idle_torque_nm(circuit_, speed) - cutting_power_w / speed;
  };
  return solve_monotone(gap, 0.0, 0.0, breakdown_slip_, true);
}

double SawMotor::torque_slope_nm_s(double cutting_power_w) const {
  const double s = steady_slip(cutting_power_w);
  const double ds = 1e-5;
  const double dt_ds =
      (operating_point(circuit_, s + ds).torque_nm - operating_point(circuit_, s - ds).torque_nm) /
      (2.0 * ds);
  // The motor's torque rises as the speed falls; the cut's (power over speed) rises too,
  // which takes from the restoring slope, and the idling losses' (speed squared) falls.
  const double speed = (1.0 - s) * circuit_.synchronous_rad_s;
  const double cut_slope = cutting_power_w / (speed * speed);
  const double idle_slope = 2.0 * idle_torque_nm(circuit_, speed) / speed;
  return dt_ds / circuit_.synchronous_rad_s - cut_slope + idle_slope;
}

}  // namespace plant_sim

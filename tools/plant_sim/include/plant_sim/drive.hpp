// The DC carriage drive: thyristor converter with its analog current loop, a Z2-52-class
// DC motor, and the carriage on its rails behind the gearbox. docs/plant.md gives the
// equations and where each number comes from.
#pragma once

#include <numbers>

namespace plant_sim {

struct MotorParameters {
  // Z2-52 class, 1500 rpm: assumed nameplate (docs/plant.md).
  double rated_power_w = 7500.0;
  double rated_voltage_v = 220.0;
  double rated_current_a = 41.0;
  double rated_speed_rpm = 1500.0;
  double armature_resistance_ohm = 0.4;  // hot, with brushes
  double armature_inductance_h = 0.008;  // with the converter's smoothing reactor
  double rotor_inertia_kg_m2 = 0.09;

  double emf_v_per_rpm() const {
    return (rated_voltage_v - armature_resistance_ohm * rated_current_a) / rated_speed_rpm;
  }
  // The same constant in SI: N m per A equals V per rad/s.
  double torque_nm_per_a() const { return emf_v_per_rpm() * 60.0 / (2.0 * std::numbers::pi); }
};

struct ConverterParameters {
  double current_loop_lag_s = 2.0 * 0.00667;  // the paper's (1/beta)/(2 T_DS s + 1)
  double current_limit_a = 82.0;              // 2x rated, for acceleration and braking
  double max_voltage_v = 242.0;               // bridge output at the smallest firing angle
};

struct CarriageParameters {
  double carriage_mass_kg = 1500.0;
  double wood_density_kg_m3 = 900.0;   // green softwood
  double gear_inertia_kg_m2 = 0.02;    // gearbox and drive wheels, at the motor shaft
  double feed_per_rpm_m_s = 0.098e-2;  // K1 = 0.098 cm/s per rpm
  double rolling_resistance = 0.01;    // rail friction as a fraction of the weight
  double breakaway_ratio = 1.5;        // static over rolling friction
  double viscous_nm_per_rpm = 3e-4;    // gearbox churning, at the motor shaft
  double feed_force_n_per_a = 8.0;     // cutting resistance per ampere of saw load current

  // Gearbox and wheel as one radius: carriage speed over motor shaft speed.
  double effective_radius_m() const { return feed_per_rpm_m_s / (2.0 * std::numbers::pi / 60.0); }
};

struct DriveParameters {
  MotorParameters motor;
  ConverterParameters converter;
  CarriageParameters carriage;

  // Everything the motor turns, at its shaft: rotor, gearbox and the moving mass.
  double shaft_inertia_kg_m2(double moving_mass_kg) const;
  // What only opposes motion, at the shaft: rail friction and the wood against the feed.
  double resisting_torque_nm(double moving_mass_kg, double cutting_force_n) const;
};

// What reaches the drive's terminals, after the computer/backup select relay.
struct DriveTerminals {
  bool run_forward = false;
  bool run_reverse = false;
  double current_reference_a = 0.0;
  bool forward_limit = false;  // hard-wired into the drive's direction enables
  bool reverse_limit = false;
  bool emergency_stop = false;
};

struct DriveState {
  double armature_current_a = 0.0;
  double armature_voltage_v = 0.0;
  double speed_rpm = 0.0;
  double position_m = 0.0;  // carriage along the rails, + forward (towards and past the saw)
  double shaft_angle_rad = 0.0;
  bool quick_stopping = false;  // braking at the current limit (e-stop or travel limit)
  bool enabled = false;         // firing pulses released
};

class CarriageDrive {
 public:
  explicit CarriageDrive(const DriveParameters& parameters) : p_(parameters) {}

  // Advances by dt (at most 1 ms), with the cutting resistance on the carriage and the
  // moving mass (carriage plus log).
  void step(double dt_s, const DriveTerminals& terminals, double cutting_force_n,
            double moving_mass_kg);

  void set_faulted(bool faulted) { faulted_ = faulted; }
  // Drive ready: powered, not faulted, emergency-stop chain closed.
  bool ready(const DriveTerminals& terminals) const {
    return !faulted_ && !terminals.emergency_stop;
  }
  // Hard end stops behind the travel limits; hitting one stops the carriage dead.
  void set_end_stops(double reverse_m, double forward_m) {
    reverse_stop_m_ = reverse_m;
    forward_stop_m_ = forward_m;
  }
  void place(double position_m) { s_.position_m = position_m; }
  int end_stop_hits() const { return end_stop_hits_; }
  int both_directions_commanded() const { return both_directions_events_; }

  const DriveState& state() const { return s_; }
  const DriveParameters& parameters() const { return p_; }
  double carriage_speed_m_s() const { return s_.speed_rpm * p_.carriage.feed_per_rpm_m_s; }

 private:
  double current_reference(const DriveTerminals& t);
  void step_current(double dt_s, double reference_a);
  void step_mechanics(double dt_s, double cutting_force_n, double moving_mass_kg, bool forward,
                      bool reverse);

  DriveParameters p_;
  DriveState s_;
  bool faulted_ = false;
  bool both_previous_ = false;
  int both_directions_events_ = 0;
  double reverse_stop_m_ = -1e9;
  double forward_stop_m_ = 1e9;
  int end_stop_hits_ = 0;
  double decay_dt_s_ = 0.0;
  double current_decay_ = 0.0;
};

}  // namespace plant_sim

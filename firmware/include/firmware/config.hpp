// Every tunable of the firmware, in one validated struct. Units are in the names, and
// each field has the type of what it holds: a physical value is a float, a count an
// unsigned integer, a switch a bool. The limits and the reasoning for each default are in
// parameter_table.hpp and docs/firmware.md. The paper's values are the defaults where
// they are sound (rho, r, the 8-sample start, the 8 m/min entry, 17.9 A); the speed PI is
// derived from the drive instead, because the PI gains the paper prints are not stable on
// its own drive (docs/paper.md).
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace firmware {

struct Config {
  // The cut.
  float current_setpoint_a = 17.9F;  // I_A*: permitted load current above no-load
  float no_load_current_a = 18.0F;   // I0, nominal: the tracked value starts here
  // The load measure (identification/load_measure.hpp): 0 the paper's I - I0, 1 the
  // transducer's current linearised against the magnetising current with the nominal
  // no-load power factor, 2 the waveform path's cycle RMS linearised with the split it
  // measures (1 while the board brings no mains cycles). docs/firmware.md says why 2.
  std::uint32_t load_measure = 2;
  float no_load_power_factor = 0.10F;  // pf0, from the saw motor's test report
  // The saw current transducer's t90, from its datasheet (0.1 s: docs/plant.md). Over a
  // mains cycle, the cut's first rise on measures 0 and 1 waits for it (load_loop.cpp).
  float current_t90_s = 0.1F;
  float entry_feed_m_min = 8.0F;    // constant feed while the blade enters; at most 8
  float entry_length_m = 0.15F;     // how far the blade goes in at entry feed
  float min_cut_feed_m_min = 3.0F;  // floor while cutting
  float max_cut_feed_m_min = 80.0F;
  float feed_rise_m_min_per_s = 120.0F;  // recovery rate of the feed (2 m/s^2)
  float feed_fall_m_min_per_s = 150.0F;  // back-off rate, faster (2.5 m/s^2)
  // The fast back-off: the load the feed settles to, I + T_j dI/dt, this far over the
  // setpoint (a share of it) brings the feed down at once. 0: off.
  float backoff_margin = 0.10F;
  // The fast back-off's prediction answers the speed this many 40 ms samples before the
  // window's mean: the measure and its derivative lag it by about half a sample.
  float backoff_speed_delay = 0.5F;
  // Through a knot the speed PI gets the braking ramp's slope as armature current at
  // once (docs/firmware.md). 0: the PI alone.
  bool knot_feed_forward = true;
  float feed_override_percent = 100.0F;  // operator override, can only lower the feed
  bool monitor_only = false;             // fixed feed, control loop open
  float monitor_feed_m_min = 20.0F;      // the fixed feed of monitor-only mode

  // Travel.
  float approach_feed_m_min = 40.0F;
  float return_feed_m_min = 60.0F;
  float creep_feed_m_min = 4.0F;  // final approach to a cam
  float acceleration_m_s2 = 2.0F;
  float braking_m_s2 = 2.5F;  // tail stop, immediate stop, feed back-off

  // Identification (docs/identification.md).
  float forgetting_factor = 0.6F;
  std::uint32_t entry_samples = 8;  // N of the one-shot start
  float kj_initial_a_per_rpm = 0.0359F;
  float kj_min_a_per_rpm = 0.002F;
  float kj_max_a_per_rpm = 0.5F;
  float excitation_min_feed_m_min = 2.4F;     // 40 rpm
  std::uint32_t estimator_reject_limit = 25;  // consecutive rejections before a fault (1 s)
  bool paper_literal_model = false;  // the paper's eq. 3-6 as printed (for comparison only)

  // Self-tuning (docs/self-tuning.md).
  float load_time_constant_s = 0.15F;  // T_j of the saw wheels (identification too)
  // r, per-unit. 1, not 0.5: robust to a heavy log's slower speed loop (docs/bench.md).
  float control_weight = 1.0F;
  // The least per-unit weight w the tuner takes (docs/self-tuning.md): with r = 1 a
  // K_j over 0.054 A/rpm (1.5 times the 30 cm log's) is tuned as one of 0.054. Below it
  // the optimum is a faster loop than the parts its model leaves out (the window's
  // mean, the measurement's lag, the estimate's noise) let stand: the heaviest logs ring.
  float control_weight_floor = 0.2F;
  float fixed_kj_a_per_rpm = 0.0F;  // > 0: tune for this K_j, not the estimate (no adaptation)
  std::uint32_t horizon_samples = 40;
  float speed_loop_time_constant_s = 0.03F;  // T_N of the closed speed loop, measured
  // 1: the tuner and the estimator take T_j and T_N as the firmware identifies them
  // (machine_identifier.hpp), the two above being the start; 0: as configured.
  bool identify_lags = true;
  float speed_loop_gain = 1.0F;    // K_N
  float current_base_a = 35.9F;    // 1 pu: saw motor rated current
  float speed_base_rpm = 1500.0F;  // 1 pu: DC motor rated speed

  // Speed loop (5 ms PI), designed for the drive in docs/plant.md.
  float speed_pi_gain_a_per_rpm = 1.0F;
  float speed_pi_integral_time_s = 0.084F;
  float speed_reference_filter_s = 0.084F;  // planned moves only: cancels the PI zero
  float armature_current_limit_a = 80.0F;
  // The drive's small lags behind the PI, from its data: the current loop's 2 T_DS and
  // the tachometer's RC filter. With the identified K_m it gives T_N.
  float drive_small_lag_s = 0.0143F;

  // Protection (docs/firmware.md, "Overload protection"). The overload level: the load
  // measure over setpoint + margin, for this long, with the feed at its floor holds the
  // feed; the fast back-off brakes harder above it. 4 s is 0.2 m of wood at the floor
  // feed: longer than the population's longest knot (0.15 m), so that only wood harder
  // than the saw for longer than a knot holds the feed.
  float overcurrent_margin_a = 6.0F;
  float overcurrent_time_s = 4.0F;
  float tach_lost_current_a = 40.0F;  // this much armature current with no speed ...
  float tach_lost_time_s = 0.3F;      // ... for this long means a lost tachometer
  float sensor_stuck_time_s = 2.0F;   // an input frozen to the count this long
  float link_timeout_s = 2.0F;        // remote control without a command this long
  float standstill_rpm = 3.0F;
  float direction_dead_time_s = 0.2F;  // standstill held this long before a reversal

  // Machine geometry.
  float loading_to_entry_m = 2.35F;    // loading cam to entry cam
  float face_beam_to_blade_m = 0.02F;  // log-face photocell ahead of the cutting line
  // The tail sensor fires this far before the exit: the braking distance from the 80 m/min
  // feed limit (v²/2a + v T_N = 0.40 m), so that every cut can end just past the exit.
  float tail_warning_m = 0.40F;
  float cam_half_width_m = 0.02F;
  float feed_per_rpm_m_s = 0.00098F;  // K1

  // Overload protection, graded (motor_protection.hpp). The saw motor's rated current is
  // current_base_a.
  std::uint32_t motor_trip_class = 10;  // IEC 60947-4-1 trip class: 10, 20 or 30
  float thermal_alarm_share = 0.9F;     // of the trip level: the warning
  float jam_current_a = 108.0F;         // stator current of the jam trip (3x rated)
  float overload_hold_s = 2.0F;         // the overload hold, then a controlled stop

  // The blade, for the gullet limit (control/gullet_limit.hpp, docs/firmware.md): a
  // 1 3/4 in pitch with a 16 mm deep gullet, whose area is about pitch x depth / 1.75.
  // The bite may fill 0.6 of it, inside the 50-75 % that test sawing in softwood found
  // the gullet can take before it spills (docs/firmware.md cites it). 0: no limit.
  float blade_pitch_mm = 44.5F;
  float gullet_area_mm2 = 407.0F;
  float blade_speed_m_s = 35.0F;  // at the saw motor's rated load
  float gullet_fill = 0.6F;
  // The log scanner's accuracy per diameter (its datasheet's): the gullet limit takes
  // the tallest cut a scan that far under the log allows. A two-axis scanner's ellipse
  // through its shadows errs by several millimetres on a real stem (docs/firmware.md).
  float scan_tolerance_cm = 0.5F;
};

enum class ConfigError : std::uint8_t {
  none,
  out_of_range,        // a value outside its table limits (which one: index)
  not_integer,         // a count or a switch given a fraction (only from text)
  inconsistent_feeds,  // min > max, entry above the maximum, creep above approach
  inconsistent_kj,     // kj_min < kj_initial < kj_max violated
};

struct ConfigCheck {
  ConfigError error;
  int index;  // into the parameter table, or -1
};

ConfigCheck validate(const Config& config);

// rpm <-> m/min through K1.
constexpr float rpm_from_m_min(float m_min, float feed_per_rpm_m_s) {
  return m_min / (60.0F * feed_per_rpm_m_s);
}
constexpr float m_min_from_rpm(float rpm, float feed_per_rpm_m_s) {
  return rpm * feed_per_rpm_m_s * 60.0F;
}

// The blade enters the wood at most this fast, whatever the configuration says: the
// paper's 8 m/min, a ceiling the blade needs.
inline constexpr float kEntryFeedCapMMin = 8.0F;

// The entry feed as a speed, under the cap.
constexpr float entry_rpm(const Config& c) {
  return rpm_from_m_min(control::min(c.entry_feed_m_min, kEntryFeedCapMMin), c.feed_per_rpm_m_s);
}

// A setpoint after the operator's override, which can only lower it.
constexpr float after_override(float setpoint_a, const Config& c) {
  return setpoint_a * c.feed_override_percent / 100.0F;
}

}  // namespace firmware

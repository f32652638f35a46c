// The parameters as the operator link and the store see them: name, unit, limits, and
// when a change takes effect. Table order is the storage order, so new parameters go
// at the end and the format version goes up.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"

namespace firmware {

enum class Takes : std::uint8_t {
  effect_now,       // the next tick uses it
  effect_next_cut,  // the estimator restarts with it at the next entry
  retune,           // the tuner's table is rebuilt in the background first
};

struct ParameterInfo {
  const char* name;
  const char* unit;
  float Config::*field;
  float minimum;
  float maximum;
  bool integer;
  Takes takes;
};

inline constexpr ParameterInfo kParameters[] = {
    {"current_setpoint_a", "A", &Config::current_setpoint_a, 1.0F, 60.0F, false, Takes::effect_now},
    {"no_load_current_a", "A", &Config::no_load_current_a, 0.0F, 60.0F, false, Takes::effect_now},
    {"entry_feed_m_min", "m/min", &Config::entry_feed_m_min, 1.0F, 8.0F, false, Takes::effect_now},
    {"entry_length_m", "m", &Config::entry_length_m, 0.02F, 1.0F, false, Takes::effect_now},
    {"min_cut_feed_m_min", "m/min", &Config::min_cut_feed_m_min, 0.5F, 40.0F, false,
     Takes::effect_now},
    {"max_cut_feed_m_min", "m/min", &Config::max_cut_feed_m_min, 8.0F, 88.0F, false,
     Takes::effect_now},
    {"feed_rise_m_min_per_s", "m/min/s", &Config::feed_rise_m_min_per_s, 1.0F, 200.0F, false,
     Takes::effect_now},
    {"feed_fall_m_min_per_s", "m/min/s", &Config::feed_fall_m_min_per_s, 1.0F, 400.0F, false,
     Takes::effect_now},
    {"feed_override_percent", "%", &Config::feed_override_percent, 10.0F, 100.0F, false,
     Takes::effect_now},
    {"monitor_only", "0/1", &Config::monitor_only, 0.0F, 1.0F, true, Takes::effect_now},
    {"monitor_feed_m_min", "m/min", &Config::monitor_feed_m_min, 1.0F, 88.0F, false,
     Takes::effect_now},
    {"approach_feed_m_min", "m/min", &Config::approach_feed_m_min, 4.0F, 88.0F, false,
     Takes::effect_now},
    {"return_feed_m_min", "m/min", &Config::return_feed_m_min, 4.0F, 88.0F, false,
     Takes::effect_now},
    {"creep_feed_m_min", "m/min", &Config::creep_feed_m_min, 0.5F, 8.0F, false, Takes::effect_now},
    {"acceleration_m_s2", "m/s2", &Config::acceleration_m_s2, 0.1F, 3.0F, false, Takes::effect_now},
    {"braking_m_s2", "m/s2", &Config::braking_m_s2, 0.2F, 3.5F, false, Takes::effect_now},
    {"forgetting_factor", "-", &Config::forgetting_factor, 0.1F, 1.0F, false,
     Takes::effect_next_cut},
    {"entry_samples", "-", &Config::entry_samples, 1.0F, 64.0F, true, Takes::effect_next_cut},
    {"kj_initial_a_per_rpm", "A/rpm", &Config::kj_initial_a_per_rpm, 0.001F, 1.0F, false,
     Takes::effect_next_cut},
    {"kj_min_a_per_rpm", "A/rpm", &Config::kj_min_a_per_rpm, 0.0005F, 1.0F, false,
     Takes::effect_next_cut},
    {"kj_max_a_per_rpm", "A/rpm", &Config::kj_max_a_per_rpm, 0.001F, 2.0F, false,
     Takes::effect_next_cut},
    {"excitation_min_feed_m_min", "m/min", &Config::excitation_min_feed_m_min, 0.5F, 7.0F, false,
     Takes::effect_next_cut},
    {"estimator_reject_limit", "ticks", &Config::estimator_reject_limit, 1.0F, 250.0F, true,
     Takes::effect_now},
    {"paper_literal_model", "0/1", &Config::paper_literal_model, 0.0F, 1.0F, true,
     Takes::effect_next_cut},
    {"load_time_constant_s", "s", &Config::load_time_constant_s, 0.01F, 2.0F, false, Takes::retune},
    {"control_weight", "-", &Config::control_weight, 0.0F, 100.0F, false, Takes::retune},
    {"fixed_kj_a_per_rpm", "A/rpm", &Config::fixed_kj_a_per_rpm, 0.0F, 1.0F, false,
     Takes::effect_now},
    {"horizon_samples", "ticks", &Config::horizon_samples, 10.0F, 200.0F, true, Takes::retune},
    {"speed_loop_time_constant_s", "s", &Config::speed_loop_time_constant_s, 0.005F, 0.5F, false,
     Takes::retune},
    {"speed_loop_gain", "-", &Config::speed_loop_gain, 0.5F, 2.0F, false, Takes::retune},
    {"current_base_a", "A", &Config::current_base_a, 1.0F, 200.0F, false, Takes::retune},
    {"speed_base_rpm", "rpm", &Config::speed_base_rpm, 100.0F, 5000.0F, false, Takes::retune},
    {"speed_pi_gain_a_per_rpm", "A/rpm", &Config::speed_pi_gain_a_per_rpm, 0.01F, 10.0F, false,
     Takes::effect_now},
    {"speed_pi_integral_time_s", "s", &Config::speed_pi_integral_time_s, 0.005F, 2.0F, false,
     Takes::effect_now},
    {"speed_reference_filter_s", "s", &Config::speed_reference_filter_s, 0.0F, 1.0F, false,
     Takes::effect_now},
    {"armature_current_limit_a", "A", &Config::armature_current_limit_a, 5.0F, 100.0F, false,
     Takes::effect_now},
    {"overcurrent_margin_a", "A", &Config::overcurrent_margin_a, 0.5F, 40.0F, false,
     Takes::effect_now},
    {"overcurrent_time_s", "s", &Config::overcurrent_time_s, 0.005F, 5.0F, false,
     Takes::effect_now},
    {"tach_lost_current_a", "A", &Config::tach_lost_current_a, 5.0F, 100.0F, false,
     Takes::effect_now},
    {"tach_lost_time_s", "s", &Config::tach_lost_time_s, 0.05F, 5.0F, false, Takes::effect_now},
    {"sensor_stuck_time_s", "s", &Config::sensor_stuck_time_s, 0.2F, 30.0F, false,
     Takes::effect_now},
    {"link_timeout_s", "s", &Config::link_timeout_s, 0.2F, 60.0F, false, Takes::effect_now},
    {"standstill_rpm", "rpm", &Config::standstill_rpm, 0.5F, 30.0F, false, Takes::effect_now},
    {"direction_dead_time_s", "s", &Config::direction_dead_time_s, 0.02F, 2.0F, false,
     Takes::effect_now},
    {"loading_to_entry_m", "m", &Config::loading_to_entry_m, 0.5F, 20.0F, false, Takes::effect_now},
    {"face_beam_to_blade_m", "m", &Config::face_beam_to_blade_m, 0.0F, 0.5F, false,
     Takes::effect_now},
    {"tail_warning_m", "m", &Config::tail_warning_m, 0.0F, 0.5F, false, Takes::effect_now},
    {"cam_half_width_m", "m", &Config::cam_half_width_m, 0.005F, 0.2F, false, Takes::effect_now},
    {"feed_per_rpm_m_s", "m/s/rpm", &Config::feed_per_rpm_m_s, 0.0001F, 0.01F, false,
     Takes::effect_now},
};

inline constexpr std::size_t kParameterCount = sizeof(kParameters) / sizeof(kParameters[0]);
static_assert(kParameterCount * sizeof(float) == sizeof(Config),
              "every Config field is in the parameter table, and nothing else is in Config");

// Index of the parameter called `name` (length-delimited), or -1.
int find_parameter(const char* name, std::size_t length);

}  // namespace firmware

// The parameters as the operator link and the store see them: name, unit, type, limits,
// and when a change takes effect. Table order is Config's declaration order and the
// storage order, so new parameters go at the end: a record an older firmware wrote holds
// a prefix of them, and loads with the rest at their defaults (parameter_storage.cpp).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"

namespace firmware {

enum class Takes : std::uint8_t {
  effect_now,       // the next tick uses it
  effect_next_cut,  // the estimator restarts with it at the next entry
  retune,           // the tuner's table is rebuilt in the background first
};

enum class ParameterType : std::uint8_t {
  real,   // a float: a physical value
  count,  // a std::uint32_t: samples, ticks
  flag,   // a bool: a switch, 0 or 1 on the link
};

// Where a parameter lives in Config, with its type: the one place that reads or writes a
// parameter by its table entry. As a number (the link's text, the limits) every type is a
// float, exact for every count the limits allow; in the store each is one 32-bit word.
class ParameterField {
 public:
  constexpr explicit ParameterField(float Config::*real) : type_(ParameterType::real) {
    member_.real = real;
  }
  constexpr explicit ParameterField(std::uint32_t Config::*count) : type_(ParameterType::count) {
    member_.count = count;
  }
  constexpr explicit ParameterField(bool Config::*flag) : type_(ParameterType::flag) {
    member_.flag = flag;
  }

  constexpr ParameterType type() const { return type_; }
  constexpr float get(const Config& c) const {
    switch (type_) {
      case ParameterType::count:
        return static_cast<float>(c.*member_.count);
      case ParameterType::flag:
        return c.*member_.flag ? 1.0F : 0.0F;
      case ParameterType::real:
        break;
    }
    return c.*member_.real;
  }
  // `v` within the limits, and whole for a count or a flag (accepts() says so).
  constexpr void set(Config& c, float v) const {
    switch (type_) {
      case ParameterType::count:
        c.*member_.count = static_cast<std::uint32_t>(v);
        return;
      case ParameterType::flag:
        c.*member_.flag = v != 0.0F;
        return;
      case ParameterType::real:
        break;
    }
    c.*member_.real = v;
  }
  // The parameter as the store keeps it: a float's bits, a count, a flag's 0 or 1.
  constexpr std::uint32_t word(const Config& c) const {
    switch (type_) {
      case ParameterType::count:
        return c.*member_.count;
      case ParameterType::flag:
        return c.*member_.flag ? 1U : 0U;
      case ParameterType::real:
        break;
    }
    return std::bit_cast<std::uint32_t>(c.*member_.real);
  }
  // False, and nothing set, for a word the type cannot hold (a flag other than 0 or 1).
  constexpr bool set_word(Config& c, std::uint32_t w) const {
    switch (type_) {
      case ParameterType::count:
        c.*member_.count = w;
        return true;
      case ParameterType::flag:
        if (w > 1U) {
          return false;
        }
        c.*member_.flag = w == 1U;
        return true;
      case ParameterType::real:
        break;
    }
    c.*member_.real = std::bit_cast<float>(w);
    return true;
  }
  // Whether the type can hold `v` exactly: a count or a flag only whole numbers.
  static constexpr bool whole(float v) {
    return v >= 0.0F && v < 4294967296.0F && static_cast<float>(static_cast<std::uint32_t>(v)) == v;
  }
  constexpr bool holds(float v) const { return type_ == ParameterType::real || whole(v); }

 private:
  ParameterType type_;
  union Member {
    float Config::*real;
    std::uint32_t Config::*count;
    bool Config::*flag;
  } member_{};
};

constexpr ParameterField field(float Config::*real) {
  return ParameterField(real);
}
constexpr ParameterField field(std::uint32_t Config::*count) {
  return ParameterField(count);
}
constexpr ParameterField field(bool Config::*flag) {
  return ParameterField(flag);
}

struct ParameterInfo {
  const char* name = nullptr;
  const char* unit = nullptr;
  ParameterField field;
  float minimum = 0.0F;
  float maximum = 0.0F;
  Takes takes = Takes::effect_now;
};

inline constexpr ParameterInfo kParameters[] = {
    {"current_setpoint_a", "A", field(&Config::current_setpoint_a), 1.0F, 60.0F, Takes::effect_now},
    {"no_load_current_a", "A", field(&Config::no_load_current_a), 0.0F, 60.0F, Takes::effect_now},
    {"load_measure", "0-2", field(&Config::load_measure), 0.0F, 2.0F, Takes::effect_now},
    {"no_load_power_factor", "-", field(&Config::no_load_power_factor), 0.01F, 0.5F,
     Takes::effect_now},
    {"current_t90_s", "s", field(&Config::current_t90_s), 0.0F, 1.0F, Takes::effect_now},
    {"entry_feed_m_min", "m/min", field(&Config::entry_feed_m_min), 1.0F, 8.0F, Takes::effect_now},
    {"entry_length_m", "m", field(&Config::entry_length_m), 0.02F, 1.0F, Takes::effect_now},
    {"min_cut_feed_m_min", "m/min", field(&Config::min_cut_feed_m_min), 0.5F, 40.0F,
     Takes::effect_now},
    {"max_cut_feed_m_min", "m/min", field(&Config::max_cut_feed_m_min), 8.0F, 88.0F,
     Takes::effect_now},
    {"feed_rise_m_min_per_s", "m/min/s", field(&Config::feed_rise_m_min_per_s), 1.0F, 200.0F,
     Takes::effect_now},
    {"feed_fall_m_min_per_s", "m/min/s", field(&Config::feed_fall_m_min_per_s), 1.0F, 400.0F,
     Takes::effect_now},
    {"backoff_margin", "-", field(&Config::backoff_margin), 0.0F, 1.0F, Takes::effect_now},
    {"backoff_speed_delay", "ticks", field(&Config::backoff_speed_delay), 0.0F, 1.0F,
     Takes::effect_now},
    {"knot_feed_forward", "0/1", field(&Config::knot_feed_forward), 0.0F, 1.0F, Takes::effect_now},
    {"feed_override_percent", "%", field(&Config::feed_override_percent), 10.0F, 100.0F,
     Takes::effect_now},
    {"monitor_only", "0/1", field(&Config::monitor_only), 0.0F, 1.0F, Takes::effect_now},
    {"monitor_feed_m_min", "m/min", field(&Config::monitor_feed_m_min), 1.0F, 88.0F,
     Takes::effect_now},
    {"approach_feed_m_min", "m/min", field(&Config::approach_feed_m_min), 4.0F, 88.0F,
     Takes::effect_now},
    {"return_feed_m_min", "m/min", field(&Config::return_feed_m_min), 4.0F, 88.0F,
     Takes::effect_now},
    {"creep_feed_m_min", "m/min", field(&Config::creep_feed_m_min), 0.5F, 8.0F, Takes::effect_now},
    {"acceleration_m_s2", "m/s2", field(&Config::acceleration_m_s2), 0.1F, 3.0F, Takes::effect_now},
    {"braking_m_s2", "m/s2", field(&Config::braking_m_s2), 0.2F, 3.5F, Takes::effect_now},
    {"forgetting_factor", "-", field(&Config::forgetting_factor), 0.1F, 1.0F,
     Takes::effect_next_cut},
    {"entry_samples", "-", field(&Config::entry_samples), 1.0F, 64.0F, Takes::effect_next_cut},
    {"kj_initial_a_per_rpm", "A/rpm", field(&Config::kj_initial_a_per_rpm), 0.001F, 1.0F,
     Takes::effect_next_cut},
    {"kj_min_a_per_rpm", "A/rpm", field(&Config::kj_min_a_per_rpm), 0.0005F, 1.0F,
     Takes::effect_next_cut},
    {"kj_max_a_per_rpm", "A/rpm", field(&Config::kj_max_a_per_rpm), 0.001F, 2.0F,
     Takes::effect_next_cut},
    {"excitation_min_feed_m_min", "m/min", field(&Config::excitation_min_feed_m_min), 0.5F, 7.0F,
     Takes::effect_next_cut},
    {"estimator_reject_limit", "ticks", field(&Config::estimator_reject_limit), 1.0F, 250.0F,
     Takes::effect_now},
    {"paper_literal_model", "0/1", field(&Config::paper_literal_model), 0.0F, 1.0F,
     Takes::effect_next_cut},
    {"load_time_constant_s", "s", field(&Config::load_time_constant_s), 0.01F, 2.0F, Takes::retune},
    {"control_weight", "-", field(&Config::control_weight), 0.0F, 100.0F, Takes::retune},
    {"control_weight_floor", "-", field(&Config::control_weight_floor), 0.0F, 100.0F,
     Takes::retune},
    {"fixed_kj_a_per_rpm", "A/rpm", field(&Config::fixed_kj_a_per_rpm), 0.0F, 1.0F,
     Takes::effect_now},
    {"horizon_samples", "ticks", field(&Config::horizon_samples), 10.0F, 200.0F, Takes::retune},
    {"speed_loop_time_constant_s", "s", field(&Config::speed_loop_time_constant_s), 0.005F, 0.5F,
     Takes::retune},
    {"identify_lags", "0/1", field(&Config::identify_lags), 0.0F, 1.0F, Takes::retune},
    {"speed_loop_gain", "-", field(&Config::speed_loop_gain), 0.5F, 2.0F, Takes::retune},
    {"current_base_a", "A", field(&Config::current_base_a), 1.0F, 200.0F, Takes::retune},
    {"speed_base_rpm", "rpm", field(&Config::speed_base_rpm), 100.0F, 5000.0F, Takes::retune},
    {"speed_pi_gain_a_per_rpm", "A/rpm", field(&Config::speed_pi_gain_a_per_rpm), 0.01F, 10.0F,
     Takes::effect_now},
    {"speed_pi_integral_time_s", "s", field(&Config::speed_pi_integral_time_s), 0.005F, 2.0F,
     Takes::effect_now},
    {"speed_reference_filter_s", "s", field(&Config::speed_reference_filter_s), 0.0F, 1.0F,
     Takes::effect_now},
    {"armature_current_limit_a", "A", field(&Config::armature_current_limit_a), 5.0F, 100.0F,
     Takes::effect_now},
    {"drive_small_lag_s", "s", field(&Config::drive_small_lag_s), 0.001F, 0.1F, Takes::effect_now},
    {"overcurrent_margin_a", "A", field(&Config::overcurrent_margin_a), 0.5F, 40.0F,
     Takes::effect_now},
    {"overcurrent_time_s", "s", field(&Config::overcurrent_time_s), 0.04F, 30.0F,
     Takes::effect_now},
    {"tach_lost_current_a", "A", field(&Config::tach_lost_current_a), 5.0F, 100.0F,
     Takes::effect_now},
    {"tach_lost_time_s", "s", field(&Config::tach_lost_time_s), 0.05F, 5.0F, Takes::effect_now},
    {"sensor_stuck_time_s", "s", field(&Config::sensor_stuck_time_s), 0.2F, 30.0F,
     Takes::effect_now},
    {"link_timeout_s", "s", field(&Config::link_timeout_s), 0.2F, 60.0F, Takes::effect_now},
    {"standstill_rpm", "rpm", field(&Config::standstill_rpm), 0.5F, 30.0F, Takes::effect_now},
    {"direction_dead_time_s", "s", field(&Config::direction_dead_time_s), 0.02F, 2.0F,
     Takes::effect_now},
    {"loading_to_entry_m", "m", field(&Config::loading_to_entry_m), 0.5F, 20.0F, Takes::effect_now},
    {"face_beam_to_blade_m", "m", field(&Config::face_beam_to_blade_m), 0.0F, 0.5F,
     Takes::effect_now},
    {"tail_warning_m", "m", field(&Config::tail_warning_m), 0.0F, 0.5F, Takes::effect_now},
    {"cam_half_width_m", "m", field(&Config::cam_half_width_m), 0.005F, 0.2F, Takes::effect_now},
    {"feed_per_rpm_m_s", "m/s/rpm", field(&Config::feed_per_rpm_m_s), 0.0001F, 0.01F,
     Takes::effect_now},
    {"motor_trip_class", "-", field(&Config::motor_trip_class), 10.0F, 30.0F, Takes::effect_now},
    {"thermal_alarm_share", "-", field(&Config::thermal_alarm_share), 0.5F, 0.99F,
     Takes::effect_now},
    {"jam_current_a", "A", field(&Config::jam_current_a), 10.0F, 400.0F, Takes::effect_now},
    {"overload_hold_s", "s", field(&Config::overload_hold_s), 0.2F, 30.0F, Takes::effect_now},
    {"blade_pitch_mm", "mm", field(&Config::blade_pitch_mm), 10.0F, 120.0F, Takes::effect_now},
    {"gullet_area_mm2", "mm2", field(&Config::gullet_area_mm2), 20.0F, 3000.0F, Takes::effect_now},
    {"blade_speed_m_s", "m/s", field(&Config::blade_speed_m_s), 5.0F, 80.0F, Takes::effect_now},
    {"gullet_fill", "-", field(&Config::gullet_fill), 0.0F, 0.9F, Takes::effect_now},
    {"scan_tolerance_cm", "cm", field(&Config::scan_tolerance_cm), 0.0F, 3.0F, Takes::effect_now},
};

inline constexpr std::size_t kParameterCount = sizeof(kParameters) / sizeof(kParameters[0]);

// Config's size as the table lays its fields out, in table order with natural alignment:
// a field missing from the table, or one out of order, changes it.
constexpr std::size_t table_layout_bytes() {
  std::size_t offset = 0;
  for (const ParameterInfo& p : kParameters) {
    const std::size_t size = p.field.type() == ParameterType::flag ? sizeof(bool) : 4U;
    offset = (offset + size - 1U) / size * size + size;
  }
  return (offset + alignof(Config) - 1U) / alignof(Config) * alignof(Config);
}
static_assert(table_layout_bytes() == sizeof(Config),
              "every Config field is in the parameter table, in order, and nothing else is");

// Index of the parameter called `name` (length-delimited), or -1.
int find_parameter(const char* name, std::size_t length);

// Sets `p` in `c` to `v` as the operator link gives it: out_of_range outside the limits
// (NaN included), not_integer for a fraction where the type holds whole numbers, and
// nothing set either way. The value's consistency with the others is validate()'s.
ConfigError assign(const ParameterInfo& p, Config& c, float v);

}  // namespace firmware

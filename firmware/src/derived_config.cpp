#include "firmware/derived_config.hpp"

#include "control/numeric.hpp"
#include "firmware/timing.hpp"

namespace firmware {
namespace {

constexpr float kSpeedTickS = kSpeedPeriod.as_seconds();
constexpr float kLoadTickS = kLoadPeriod.as_seconds();
// The tachogenerator's commutator ripple, cycles per turn of the motor (the Z2-52
// drive's; docs/plant.md). The entry's frozen-reading check waits 1.5 of its cycles.
constexpr float kTachRippleCyclesPerRev = 16.0F;

// Whole 5 ms ticks in `seconds`, rounded to nearest, at least one.
std::uint32_t ticks_for(float seconds) {
  return periods_for(seconds, kSpeedTickS);
}

}  // namespace

FastLimits fast_limits(const Config& c) {
  FastLimits l;
  const auto hold = [&l](Hold h, std::uint32_t ticks) {
    l.hold_ticks[static_cast<int>(h)] = ticks;
  };
  hold(Hold::first_sample, 1U);
  hold(Hold::two_samples, 2U);
  hold(Hold::three_samples, 3U);
  hold(Hold::low_current_time, ticks_for(0.2F));
  hold(Hold::stuck_time, ticks_for(c.sensor_stuck_time_s));
  hold(Hold::lost_time, ticks_for(c.tach_lost_time_s));
  l.entry_rpm = entry_rpm(c);
  // A live tachometer's reading moves by a count within one and a half of its ripple
  // cycles, at the slowest feed the check admits; at least 40 ms.
  const float slowest_rpm = control::max(kStillShareOfEntry * l.entry_rpm, 1.0F);
  const float ripple_period_s = 60.0F / (kTachRippleCyclesPerRev * slowest_rpm);
  hold(Hold::ripple_time, ticks_for(control::max(0.04F, 1.5F * ripple_period_s)));
  hold(Hold::backwards_time, ticks_for(0.1F));
  const float tau = c.speed_reference_filter_s;
  l.prefilter_gain = tau > 0.0F ? 1.0F - control::exp(-kSpeedTickS / tau) : 1.0F;
  l.jam_a = c.jam_current_a;
  return l;
}

control::PiConfig<float> speed_pi_config(const Config& c) {
  return {c.speed_pi_gain_a_per_rpm,
          c.speed_pi_integral_time_s,
          kSpeedTickS,
          {-c.armature_current_limit_a, c.armature_current_limit_a}};
}

identification::KjEstimatorConfig<float> estimator_config(const Config& c) {
  identification::KjEstimatorConfig<float> e;
  e.sample_period_s = kLoadTickS;
  e.load_time_constant_s = c.load_time_constant_s;
  e.initial_samples = static_cast<int>(c.entry_samples);
  e.forgetting_factor = c.forgetting_factor;
  e.kj_min_a_per_rpm = c.kj_min_a_per_rpm;
  e.kj_max_a_per_rpm = c.kj_max_a_per_rpm;
  e.kj_initial_a_per_rpm = c.kj_initial_a_per_rpm;
  e.min_speed_rpm = rpm_from_m_min(c.excitation_min_feed_m_min, c.feed_per_rpm_m_s);
  e.form = c.paper_literal_model ? identification::ModelForm::paper_literal
                                 : identification::ModelForm::zero_order_hold;
  return e;
}

control::SelfTunerConfig<float> tuner_config(const Config& c) {
  control::SelfTunerConfig<float> t;
  t.sample_period_s = kLoadTickS;
  t.speed_loop_time_constant_s = c.speed_loop_time_constant_s;
  t.load_time_constant_s = c.load_time_constant_s;
  t.speed_loop_gain = c.speed_loop_gain;
  t.control_weight = c.control_weight;
  t.min_weight = c.control_weight_floor;
  t.current_base_a = c.current_base_a;
  t.speed_base_rpm = c.speed_base_rpm;
  t.horizon_samples = static_cast<int>(c.horizon_samples);
  return t;
}

control::OutputLimits<float> feed_limits(const Config& c) {
  const float k1 = c.feed_per_rpm_m_s;
  const float override = c.feed_override_percent / 100.0F;
  const float low = rpm_from_m_min(c.min_cut_feed_m_min, k1);
  const float high = control::max(low, rpm_from_m_min(c.max_cut_feed_m_min * override, k1));
  return {low, high, rpm_from_m_min(c.feed_rise_m_min_per_s * kLoadTickS, k1),
          rpm_from_m_min(c.feed_fall_m_min_per_s * kLoadTickS, k1)};
}

}  // namespace firmware

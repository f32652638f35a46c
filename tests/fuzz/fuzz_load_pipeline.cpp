// Fuzz target: the 40 ms pipeline (K_j estimator, self-tuner, load-current PID) fed any
// measurements, wired as firmware/src/load_loop.cpp's run_identification_and_control
// wires them, with the firmware's own configuration. The input is a header byte (model
// form, override, monitor-only: settings an operator may choose) and then one 9-byte
// window per 40 ms tick: a flag byte (cycle state, blade in the wood, drive saturated,
// each value raw or fixed point) and the load current [A] and feed [rpm] as 4 bytes
// each: raw, any float is possible (NaN, infinities, denormals); in fixed point
// (int32 / 65536) realistic values are easy to reach. What must hold at every tick:
//  - the feed is finite; in the cut within the firmware's feed limits (0 <= min cut feed
//    .. max cut feed x override) and the rise and fall limits; at the entry between the
//    creep feed and the entry feed (never above 8 m/min);
//  - K_j is finite and within [kj_min, kj_max], P within its bounds; a non-finite or
//    unmeasurable sample is rejected as such and a frozen or rejected update leaves K_j
//    exactly as it was;
//  - the PID coefficients are finite; a fresh set keeps the identified closed loop
//    stable, and a fallback is exactly the last good set;
//  - a non-finite or absurd error holds the PID's output.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "control/incremental_pid.hpp"
#include "control/self_tuner.hpp"
#include "control/stability.hpp"
#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "fuzz_check.hpp"
#include "identification/kj_estimator.hpp"

namespace {

using firmware::Config;
using firmware::rpm_from_m_min;
using saw::fuzz::require;
using Estimator = identification::KjEstimator<float>;

using firmware::estimator_config;
using firmware::feed_limits;

// The table is built once: configure() is background work, and the tuner it leaves is
// copied for every input so that no state passes from one input to the next.
const control::SelfTuner<float>& configured_tuner() {
  static const control::SelfTuner<float> tuner = [] {
    control::SelfTuner<float> t;
    require(t.configure(firmware::tuner_config(Config{})) == control::TunerError::none,
            "the default tuner builds");
    return t;
  }();
  return tuner;
}

float value_of(const std::uint8_t* p, bool raw) {
  const std::uint32_t bits =
      static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8U |
      static_cast<std::uint32_t>(p[2]) << 16U | static_cast<std::uint32_t>(p[3]) << 24U;
  return raw ? std::bit_cast<float>(bits)
             : static_cast<float>(std::bit_cast<std::int32_t>(bits)) / 65536.0F;
}

Config config_from(unsigned header) {
  Config c;
  c.paper_literal_model = (header & 1U) != 0U;
  c.monitor_only = (header & 2U) != 0U;
  constexpr float kOverrides[] = {100.0F, 80.0F, 50.0F, 10.0F};
  c.feed_override_percent = kOverrides[(header >> 2U) & 3U];
  require(firmware::validate(c).error == firmware::ConfigError::none, "a valid configuration");
  return c;
}

bool same(const control::PidCoefficients<float>& a, const control::PidCoefficients<float>& b) {
  return std::bit_cast<std::uint32_t>(a.p0) == std::bit_cast<std::uint32_t>(b.p0) &&
         std::bit_cast<std::uint32_t>(a.p1) == std::bit_cast<std::uint32_t>(b.p1) &&
         std::bit_cast<std::uint32_t>(a.p2) == std::bit_cast<std::uint32_t>(b.p2);
}

void check_estimate(const Estimator& e, float before, const identification::LoadSample<float>& s,
                    identification::EstimatorStatus status) {
  using identification::EstimatorFault;
  using identification::EstimatorStatus;
  const auto& cfg = e.config();
  const float kj = e.kj_a_per_rpm();
  require(std::isfinite(kj) && kj >= cfg.kj_min_a_per_rpm && kj <= cfg.kj_max_a_per_rpm,
          "K_j is finite and within [kj_min, kj_max]");
  const float p = e.health().covariance;
  require(std::isfinite(p) && p >= cfg.covariance_min && p <= cfg.covariance_max,
          "the covariance is finite and within its bounds");
  if (!std::isfinite(s.load_current_a) || !std::isfinite(s.speed_rpm)) {
    require(status == EstimatorStatus::rejected &&
                e.health().last_fault == EstimatorFault::non_finite_input,
            "a non-finite sample is rejected as such");
  } else if (std::fabs(s.load_current_a) > cfg.max_abs_current_a ||
             std::fabs(s.speed_rpm) > cfg.max_abs_speed_rpm) {
    require(status == EstimatorStatus::rejected &&
                e.health().last_fault == EstimatorFault::input_out_of_range,
            "an unmeasurable sample is rejected as such");
  }
  if (status == EstimatorStatus::frozen || status == EstimatorStatus::rejected) {
    require(std::bit_cast<std::uint32_t>(kj) == std::bit_cast<std::uint32_t>(before),
            "a frozen or rejected update leaves K_j as it was");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using firmware::CycleState;
  if (size == 0) {
    return 0;
  }
  const Config c = config_from(data[0]);
  Estimator estimator(estimator_config(c));
  control::SelfTuner<float> tuner = configured_tuner();
  const control::OutputLimits<float> limits = feed_limits(c);
  control::IncrementalPid<float> pid(limits);
  control::PidCoefficients<float> coefficients{0.0F, 0.0F, 0.0F};
  CycleState previous = CycleState::idle;
  const float k1 = c.feed_per_rpm_m_s;
  const float setpoint = c.current_setpoint_a * c.feed_override_percent / 100.0F;
  const float entry_rpm = rpm_from_m_min(control::min(c.entry_feed_m_min, 8.0F), k1);
  const float creep_rpm = rpm_from_m_min(c.creep_feed_m_min, k1);
  require(limits.minimum >= 0.0F && limits.maximum <= rpm_from_m_min(c.max_cut_feed_m_min, k1),
          "the feed limits lie within 0 .. the maximum cut feed");

  constexpr std::size_t kWindowBytes = 9;
  for (std::size_t at = 1; at + kWindowBytes <= size; at += kWindowBytes) {
    const unsigned flags = data[at];
    constexpr CycleState kStates[] = {CycleState::entry, CycleState::cut, CycleState::cut,
                                      CycleState::approach};
    const CycleState s = kStates[flags & 3U];
    const identification::LoadSample<float> sample{value_of(data + at + 1, (flags & 16U) != 0U),
                                                   value_of(data + at + 5, (flags & 32U) != 0U)};
    const identification::Excitation excitation{(flags & 4U) != 0U, (flags & 8U) != 0U};
    const float speed_reference = sample.speed_rpm;  // what the 5 ms loop last commanded
    float feed = 0.0F;

    // run_identification_and_control(), step for step.
    if (s == CycleState::entry && previous != CycleState::entry) {
      estimator = Estimator(estimator_config(c));
    }
    if (s == CycleState::entry || s == CycleState::cut) {
      const float before = estimator.kj_a_per_rpm();
      check_estimate(estimator, before, sample, estimator.update(sample, excitation));
    }
    const float error = setpoint - sample.load_current_a;
    if (s == CycleState::cut) {
      if (previous != CycleState::cut) {
        pid.set_limits(limits);
        pid.switch_in(speed_reference, error);
      }
      const float kj = estimator.kj_a_per_rpm();
      const control::PidCoefficients<float> last = coefficients;
      const auto tuned = tuner.tune(kj);
      coefficients = tuned.coefficients;
      require(coefficients.finite(), "the PID coefficients are finite");
      if (tuned.status == control::TuneStatus::ok ||
          tuned.status == control::TuneStatus::extrapolated) {
        // Poles inside the tuner's radius, with room for the rescaling's rounding.
        const auto normalised = coefficients.scaled(tuner.config().speed_loop_gain * kj);
        require(control::closed_loop_stable(tuner.model(), normalised,
                                            tuner.config().max_pole_radius + 0.005F),
                "fresh PID coefficients keep the identified closed loop stable");
      } else {
        require(same(coefficients, last), "a tuner fallback is the last good set, exactly");
      }
      const float held = pid.output();
      if (c.monitor_only) {
        feed = control::min(rpm_from_m_min(c.monitor_feed_m_min, k1), pid.limits().maximum);
        pid.switch_in(feed, error);
      } else {
        feed = pid.step(error, coefficients);
        if (!std::isfinite(error)) {
          require(feed == held && pid.status() == control::PidStepStatus::held,
                  "a non-finite error holds the feed");
        }
        const float slack = 1e-4F * limits.maximum;
        require(feed - held <= limits.max_rise + slack && held - feed <= limits.max_fall + slack,
                "the feed rises and falls no faster than its limits");
      }
      require(std::isfinite(feed) && feed >= limits.minimum && feed <= limits.maximum,
              "the cut's feed is finite and within the feed limits");
    } else if (s == CycleState::entry) {
      float guard = entry_rpm;
      if (sample.load_current_a > setpoint) {
        guard = entry_rpm * setpoint / sample.load_current_a;
        const float kj = estimator.kj_a_per_rpm();
        if (estimator.health().phase == identification::EstimatorPhase::tracking && kj > 0.0F) {
          guard = control::min(guard, setpoint / kj);
        }
      }
      feed = control::max(creep_rpm, guard);
      require(std::isfinite(feed) && feed >= creep_rpm && feed <= entry_rpm,
              "the entry feed is finite, between the creep and the entry feed");
    }
    previous = s;
  }
  return 0;
}

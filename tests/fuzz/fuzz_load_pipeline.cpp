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
using firmware::CycleState;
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

// One input's pipeline, built fresh so that no state passes from one input to the next.
// The members are declared in the order the firmware builds them, which is the order
// they are initialised in.
struct Pipeline {
  explicit Pipeline(const Config& config)
      : c(config),
        estimator(estimator_config(c)),
        tuner(configured_tuner()),
        limits(feed_limits(c)),
        pid(limits),
        k1(c.feed_per_rpm_m_s),
        setpoint_a(c.current_setpoint_a * c.feed_override_percent / 100.0F),
        entry_rpm(rpm_from_m_min(control::min(c.entry_feed_m_min, 8.0F), k1)),
        creep_rpm(rpm_from_m_min(c.creep_feed_m_min, k1)) {
    require(limits.minimum >= 0.0F && limits.maximum <= rpm_from_m_min(c.max_cut_feed_m_min, k1),
            "the feed limits lie within 0 .. the maximum cut feed");
  }

  Config c;
  Estimator estimator;
  control::SelfTuner<float> tuner;
  control::OutputLimits<float> limits;
  control::IncrementalPid<float> pid;
  control::PidCoefficients<float> coefficients{0.0F, 0.0F, 0.0F};
  CycleState previous = CycleState::idle;
  float k1;
  float setpoint_a;
  float entry_rpm;
  float creep_rpm;
};

struct Window {
  CycleState state;
  identification::LoadSample<float> sample;
  identification::Excitation excitation;
};

constexpr std::size_t kWindowBytes = 9;

Window window_at(const std::uint8_t* p) {
  const unsigned flags = p[0];
  constexpr CycleState kStates[] = {CycleState::entry, CycleState::cut, CycleState::cut,
                                    CycleState::approach};
  return Window{kStates[flags & 3U],
                {value_of(p + 1, (flags & 16U) != 0U), value_of(p + 5, (flags & 32U) != 0U)},
                {(flags & 4U) != 0U, (flags & 8U) != 0U}};
}

void retune(Pipeline& p) {
  const float kj = p.estimator.kj_a_per_rpm();
  const control::PidCoefficients<float> last = p.coefficients;
  const auto tuned = p.tuner.tune(kj);
  p.coefficients = tuned.coefficients;
  require(p.coefficients.finite(), "the PID coefficients are finite");
  if (tuned.status == control::TuneStatus::ok ||
      tuned.status == control::TuneStatus::extrapolated) {
    // Poles inside the tuner's radius, with room for the rescaling's rounding.
    const auto normalised = p.coefficients.scaled(p.tuner.config().speed_loop_gain * kj);
    require(control::closed_loop_stable(p.tuner.model(), normalised,
                                        p.tuner.config().max_pole_radius + 0.005F),
            "fresh PID coefficients keep the identified closed loop stable");
  } else {
    require(same(p.coefficients, last), "a tuner fallback is the last good set, exactly");
  }
}

void run_cut(Pipeline& p, float speed_reference_rpm, float error_a) {
  if (p.previous != CycleState::cut) {
    p.pid.set_limits(p.limits);
    p.pid.switch_in(speed_reference_rpm, error_a);
  }
  retune(p);
  const float held = p.pid.output();
  float feed = 0.0F;
  if (p.c.monitor_only) {
    feed = control::min(rpm_from_m_min(p.c.monitor_feed_m_min, p.k1), p.pid.limits().maximum);
    p.pid.switch_in(feed, error_a);
  } else {
    feed = p.pid.step(error_a, p.coefficients);
    if (!std::isfinite(error_a)) {
      require(feed == held && p.pid.status() == control::PidStepStatus::held,
              "a non-finite error holds the feed");
    }
    const float slack = 1e-4F * p.limits.maximum;
    require(feed - held <= p.limits.max_rise + slack && held - feed <= p.limits.max_fall + slack,
            "the feed rises and falls no faster than its limits");
  }
  require(std::isfinite(feed) && feed >= p.limits.minimum && feed <= p.limits.maximum,
          "the cut's feed is finite and within the feed limits");
}

void run_entry(const Pipeline& p, const identification::LoadSample<float>& sample) {
  float guard = p.entry_rpm;
  if (sample.load_current_a > p.setpoint_a) {
    guard = p.entry_rpm * p.setpoint_a / sample.load_current_a;
    const float kj = p.estimator.kj_a_per_rpm();
    if (p.estimator.health().phase == identification::EstimatorPhase::tracking && kj > 0.0F) {
      guard = control::min(guard, p.setpoint_a / kj);
    }
  }
  const float feed = control::max(p.creep_rpm, guard);
  require(std::isfinite(feed) && feed >= p.creep_rpm && feed <= p.entry_rpm,
          "the entry feed is finite, between the creep and the entry feed");
}

// run_identification_and_control(), step for step.
void run_tick(Pipeline& p, const Window& w) {
  const float speed_reference_rpm = w.sample.speed_rpm;  // what the 5 ms loop last commanded
  if (w.state == CycleState::entry && p.previous != CycleState::entry) {
    p.estimator = Estimator(estimator_config(p.c));
  }
  if (w.state == CycleState::entry || w.state == CycleState::cut) {
    const float before = p.estimator.kj_a_per_rpm();
    check_estimate(p.estimator, before, w.sample, p.estimator.update(w.sample, w.excitation));
  }
  const float error_a = p.setpoint_a - w.sample.load_current_a;
  if (w.state == CycleState::cut) {
    run_cut(p, speed_reference_rpm, error_a);
  } else if (w.state == CycleState::entry) {
    run_entry(p, w.sample);
  }
  p.previous = w.state;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  Pipeline pipeline(config_from(data[0]));
  for (std::size_t at = 1; at + kWindowBytes <= size; at += kWindowBytes) {
    run_tick(pipeline, window_at(data + at));
  }
  return 0;
}

// What each part of the firmware takes from the one Config, derived in one place: the
// speed PI's, the estimator's, the tuner's and the load PID's own configurations, and
// the 5 ms loop's debounce counts and filter gain (computed when the background
// publishes a configuration, so the 5 ms loop only copies them).
#pragma once

#include <cstdint>

#include "control/incremental_pi.hpp"
#include "control/incremental_pid.hpp"
#include "control/self_tuner.hpp"
#include "firmware/config.hpp"
#include "identification/kj_estimator.hpp"

namespace firmware {

// The debounce policies of the 5 ms checks (supervisor.hpp): how long a check's
// condition must hold before it counts, by name.
enum class Hold : std::uint8_t {
  first_sample,      // at once: a safety input, a computed verdict
  two_samples,       // a one-sample glitch is ignored
  three_samples,     // a converter at a rail: a spike is not a broken wire
  low_current_time,  // 0.2 s: a running saw never draws under half its no-load current
  stuck_time,        // sensor_stuck_time_s
  lost_time,         // tach_lost_time_s
  ripple_time,       // 1.5 commutator ripple cycles at the entry feed, at least 40 ms
  backwards_time,    // 0.1 s
  count_,
};
inline constexpr int kHoldCount = static_cast<int>(Hold::count_);
static_assert(kHoldCount == 8, "FastLimits gives each policy a default");

// What the 5 ms loop derives from its configuration.
// The tachometer-still check (supervisor.hpp) judges the entry above this share of the
// entry feed, and its hold is 1.5 ripple cycles there: a hard log's entry goes below the
// entry feed (the guard, the knot watch), where a live reading can stand for longer.
inline constexpr float kStillShareOfEntry = 0.8F;

struct FastLimits {
  std::uint32_t hold_ticks[kHoldCount] = {1, 1, 1, 1, 1, 1, 1, 1};  // by Hold
  float entry_rpm = 0.0F;                                           // the entry feed, as a speed
  float prefilter_gain = 1.0F;  // 1 - exp(-T/tau) of the planned-move prefilter
  float jam_a = 108.0F;         // the stator current of the jam trip

  std::uint32_t ticks(Hold h) const { return hold_ticks[static_cast<int>(h)]; }
};

FastLimits fast_limits(const Config& c);
control::PiConfig<float> speed_pi_config(const Config& c);
identification::KjEstimatorConfig<float> estimator_config(const Config& c);
control::SelfTunerConfig<float> tuner_config(const Config& c);
// The cut's feed: its floor, its ceiling under the override, its rise and fall rates.
control::OutputLimits<float> feed_limits(const Config& c);

}  // namespace firmware

// The fast back-off of the load-current loop, once per 40 ms sample, beside the PID.
//
// The saw's load lags the feed by T_j, so a PID that sees the load coming up through a
// knot reacts late, and then keeps coming down while the load is high only because it
// lags. For a first-order lag, I + T_j dI/dt = K_j n exactly: the load that the present
// speed settles to. (Through the transducer's lag as well, the caller gives the sum of
// the lags and the speed as that measure sees it, seen_speed.hpp.) The episode begins when that
// prediction is over the setpoint by more than the margin and the gain it implies, predicted /
// speed, is over the K_j identified before this sample by as much: the wood changed, not the feed
// (the loop's own overshoot is no knot). Then:
// - the feed is the lower of the present speed scaled by setpoint / predicted and
//   setpoint / K_j (the estimate catches up with the knot within a few samples), never
//   above the feed at the episode's start (the higher of this sample's mean speed and
//   the last's: the 5 ms knot watch has often begun to brake within the sample); once
//   the estimate falls, it lags the knot's passing, and the prediction alone sets the feed;
// - the episode ends when the estimate, having risen over the margin, is back within
//   it of its value at the start (the knot has passed: the feed is back where it was);
//   or when the load has settled within the margin of the setpoint (a hard band: the
//   feed is where it holds); or when the load is under that band and a fresh estimate
//   is not over its start (nothing harder is left to hold off; a frozen estimate, the
//   drive at its limit while braking, says nothing of the wood). The PID then
//   continues from that feed.
// An episode that begins within kClusterSamples of the last one's end is the same
// cluster of knots: it keeps the first one's feed and K_j, not the knot's own.
// Numbers in, numbers out; the PID itself stays the caller's.
#pragma once

#include <cstdint>

#include "control/load_prediction.hpp"
#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct BackOffInput {
  Scalar load_a;        // the load measure of this sample
  Scalar setpoint_a;    // in the same measure
  Scalar trip_a;        // and the overcurrent protection's level
  Scalar speed_rpm;     // the carriage's mean speed over the sample
  Scalar seen_rpm;      // and as the measure sees it (seen_speed.hpp)
  Scalar kj_before;     // K_j as identified before this sample [A/rpm]
  Scalar kj_a_per_rpm;  // and after it
  Scalar load_lag_s;    // T_j
  Scalar sample_period_s;
  Scalar margin;         // a share of the setpoint, and of K_j
  bool estimate_fresh;   // K_j was updated by this sample (not frozen, not rejected)
  bool lagging_measure;  // the measure, and so the estimate, come through a transducer's lag
  Scalar speed_delay;    // how many samples back the prediction answers the speed, 0 to 1
};

template <Real Scalar>
struct BackOffDecision {
  bool engaged;  // the feed below replaces the PID's
  Scalar feed_rpm;
  Scalar ceiling_rpm;  // not engaged: the most the PID may give (0: no bound)
};

template <Real Scalar>
class LoadBackOff {
 public:
  // An episode ends after this many samples whatever happens (2 s).
  static constexpr std::uint32_t kMaxSamples = 50;
  static constexpr std::uint32_t kClusterSamples = 25;  // 1 s
  // After an episode the load dips under the setpoint only because it lags the feed's
  // dip; for this many lags the PID may not take the feed past where it was before.
  static constexpr Scalar kAftermathLags = Scalar{3};
  // Short of the setpoint band, the cap holds until the carriage has run at it (within
  // 2 %) for one lag: then the load it shows is the wood's, not the lag's.
  static constexpr auto kAtCap = static_cast<Scalar>(0.98);
  static constexpr Scalar kAtCapLags = Scalar{1};

  // A new cut: no history. The first sample after it only primes the derivative.
  void reset() { *this = LoadBackOff{}; }

  BackOffDecision<Scalar> step(const BackOffInput<Scalar>& in) {
    const Scalar rise_a =
        lag_rise_a(in.load_a, previous_load_a_, in.load_lag_s, in.sample_period_s);
    // The prediction answers the speed of an earlier time: the measure and its
    // derivative are each half a sample or more behind the window's mean speed, and
    // while the carriage brakes the speed falls by a tenth in a sample.
    const Scalar driving_rpm = in.seen_rpm - in.speed_delay * (in.seen_rpm - previous_seen_rpm_);
    const Scalar moving_rpm = in.speed_rpm - in.speed_delay * (in.speed_rpm - previous_speed_rpm_);
    const Scalar earlier_rpm = previous_speed_rpm_;
    previous_seen_rpm_ = in.seen_rpm;
    previous_speed_rpm_ = in.speed_rpm;
    const bool primed = primed_;
    previous_load_a_ = in.load_a;
    primed_ = true;
    if (!primed || !valid(in)) {
      active_ = false;
      return {false, Scalar{0}, Scalar{0}};
    }
    const Scalar predicted_a = in.load_a + rise_a;
    const Scalar over = Scalar{1} + in.margin;
    if (!active_ && in.load_a > in.setpoint_a && predicted_a > over * in.setpoint_a &&
        predicted_a > over * in.kj_before * driving_rpm) {
      active_ = true;
      samples_ = 0;
      if (since_end_ > kClusterSamples || episodes_ == 0U) {
        // The 5 ms knot watch may have begun braking in this window already (the last
        // window's speed may be a nonsense one's: compared only once it is a number).
        feed_before_rpm_ =
            is_finite(earlier_rpm) && earlier_rpm > in.speed_rpm ? earlier_rpm : in.speed_rpm;
        kj_start_ = in.kj_before;
        in_cluster_ = 0U;
      }
      ++in_cluster_;
      estimate_rose_ = false;
      ++episodes_;
    }
    if (!active_) {
      since_end_ = since_end_ < kClusterSamples + 1U ? since_end_ + 1U : since_end_;
      // Past 3 T_j, a load still under the setpoint band is one the feed before would
      // bring back (a cluster held the feed down longer): the PID may not race it.
      const bool lagging =
          static_cast<Scalar>(since_end_) * in.sample_period_s < kAftermathLags * in.load_lag_s;
      // Once the carriage has run at the cap for a lag, a load still short of the band is
      // softer wood, not the lag: the cap goes (on the mill population it held the feed
      // at the knot's start through whole soft stretches, 0.3 % of throughput).
      const bool at_cap = in.speed_rpm >= kAtCap * feed_before_rpm_;
      at_cap_samples_ =
          at_cap ? static_cast<std::uint8_t>(at_cap_samples_ < 0xFFU ? at_cap_samples_ + 1U : 0xFFU)
                 : std::uint8_t{0};
      const bool settled_at_cap =
          static_cast<Scalar>(at_cap_samples_) * in.sample_period_s >= kAtCapLags * in.load_lag_s;
      const bool short_of_band =
          in.load_a < in.setpoint_a - in.margin * in.setpoint_a && !settled_at_cap;
      const bool aftermath =
          episodes_ > 0U && since_end_ <= kClusterSamples && (lagging || short_of_band);
      return {false, Scalar{0}, aftermath ? feed_before_rpm_ : Scalar{0}};
    }
    return during(in, predicted_a, rise_a, {driving_rpm, moving_rpm});
  }

  bool active() const { return active_; }
  std::uint32_t episodes() const { return episodes_; }

 private:
  static bool valid(const BackOffInput<Scalar>& in) {
    const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
    return is_finite(in.load_a) && positive(in.setpoint_a) && is_finite(in.trip_a) &&
           is_finite(in.speed_rpm) && is_finite(in.seen_rpm) && positive(in.kj_before) &&
           positive(in.kj_a_per_rpm) && positive(in.load_lag_s) && positive(in.sample_period_s) &&
           positive(in.margin) && in.speed_delay >= Scalar{0} && in.speed_delay <= Scalar{1};
  }

  // The speed the prediction answers as the measure sees it, and the carriage's own.
  struct Driving {
    Scalar seen_rpm;
    Scalar moving_rpm;
  };

  BackOffDecision<Scalar> during(const BackOffInput<Scalar>& in, Scalar predicted_a, Scalar rise_a,
                                 Driving driving) {
    const Scalar band_a = in.margin * in.setpoint_a;
    const Scalar by_estimate_rpm = in.setpoint_a / in.kj_a_per_rpm;
    // With the load over the trip's level the protection's timer runs: then the lower of
    // the seen speed and the carriage's own, which asks for more braking while the
    // measure still shows the faster feed (on a measure without a transducer's lag the
    // two are one).
    const Scalar scaled_rpm =
        in.load_a > in.trip_a ? min(driving.seen_rpm, driving.moving_rpm) : driving.seen_rpm;
    const Scalar by_prediction_rpm =
        predicted_a > in.setpoint_a ? scaled_rpm * in.setpoint_a / predicted_a : by_estimate_rpm;
    // Through a transducer the estimate lags the knot's passing by the transducer's lag
    // as well (on paper-fig6 it peaked at 1.6 K_j 60 ms after the knot had left): once
    // it falls while the load heads well under the setpoint, the prediction alone says
    // how far back the feed may come, up to where it was. Without that lag the estimate
    // is the better guide: the same relief there set fixed-pid's loop swinging into
    // trips (9 more of 1000 logs).
    const bool relief = in.lagging_measure && in_cluster_ == 1U && in.kj_a_per_rpm < in.kj_before &&
                        predicted_a < in.setpoint_a - band_a;
    const Scalar relieved_rpm =
        predicted_a > Scalar{0} ? driving.seen_rpm * in.setpoint_a / predicted_a : feed_before_rpm_;
    const Scalar feed_rpm =
        min(relief ? relieved_rpm : min(by_estimate_rpm, by_prediction_rpm), feed_before_rpm_);
    ++samples_;
    const Scalar harder_kj = (Scalar{1} + in.margin) * kj_start_;
    const bool harder = harder_kj < in.kj_a_per_rpm;
    const bool passed = estimate_rose_ && !harder;
    estimate_rose_ = estimate_rose_ || harder;
    const bool settled = abs(in.load_a - in.setpoint_a) < band_a && abs(rise_a) < band_a;
    // A frozen estimate (the drive at its limit while braking) says nothing of the wood.
    const bool relieved = in.estimate_fresh && !harder && in.load_a < in.setpoint_a - band_a;
    if (passed || settled || relieved || samples_ >= kMaxSamples) {
      active_ = false;
      since_end_ = 0;
    }
    return {true, feed_rpm, Scalar{0}};
  }

  Scalar previous_load_a_ = Scalar{0};
  Scalar previous_seen_rpm_ = Scalar{0};
  Scalar previous_speed_rpm_ = Scalar{0};
  Scalar feed_before_rpm_ = Scalar{0};
  Scalar kj_start_ = Scalar{0};
  std::uint32_t samples_ = 0;
  std::uint32_t since_end_ = 0;  // samples since the last episode ended
  std::uint32_t episodes_ = 0;
  std::uint32_t in_cluster_ = 0;  // episodes in the cluster under way
  bool active_ = false;
  bool estimate_rose_ = false;  // the estimate has caught the harder wood
  bool primed_ = false;
  std::uint8_t at_cap_samples_ = 0;  // in a row after an episode at its cap, up to 255
};

}  // namespace control

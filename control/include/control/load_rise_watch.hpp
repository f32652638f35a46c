// The knot watch of the 5 ms loop: the same test as the fast back-off's
// (load_back_off.hpp), on the waveform path's half mains cycles, one a tick
// (identification/half_cycle_meter.hpp), or on the transducer's 5 ms samples, rather than
// on the 40 ms window's mean. A window's mean shows a knot half a window late, and the
// 40 ms loop acts only at the window's end; the carriage can brake 0.25 m/min in each
// 5 ms tick before it.
//
// It works on pairs: the mean of the last two values. Consecutive half cycles sit a
// quarter cycle apart, and off the nominal frequency what their windows leave of the
// square's ripple changes sign from one to the next: a pair cancels that, and the
// derivative between pairs a tick apart spans two ticks, a whole period of the ripple,
// where the lag would multiply it by T_j / 5 ms = 30 into a false knot. Then, as in the
// back-off, the load the present feed settles to is I + T dI/dt, and a knot is that
// prediction over the setpoint by the margin, with the gain it implies over the 40 ms
// loop's K_j by as much. The gain is the prediction over the same prediction of the speed
// as the measure sees it (seen_speed.hpp): the speed of the moment would read the
// measure's lag as harder wood while the carriage brakes. Its answer is a ceiling on the
// feed, setpoint / gain, for the caller to hold until the 40 ms loop has seen the ticks;
// and each pair's gain, which the caller weighs against the 40 ms loop's estimate.
//
// On the transducer the samples come every 5 ms and a block of a mains cycle's worth of
// them takes a value's place (their mean cancels the square's ripple at twice the mains
// frequency, which the 5 ms sampling aliases into an alternation); the pairs slide by one
// sample, so a knot is judged every tick. Numbers in, numbers out.
#pragma once

#include <cstdint>

#include "control/load_prediction.hpp"
#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct RiseWatchInput {
  Scalar load_a;        // the half cycle's load (or the sample's), in the 40 ms loop's measure
  Scalar seen_rpm;      // the mean speed over it as the measure sees it (seen_speed.hpp)
  Scalar speed_rpm;     // and that speed now
  Scalar cycle_s;       // the values' spacing (a tick, or a block), the derivative's span
  Scalar setpoint_a;    // in the same measure, after the override
  Scalar kj_a_per_rpm;  // the 40 ms loop's K_j
  Scalar load_lag_s;    // the lag the measure shows: T_j, and the transducer's
  Scalar margin;        // a share of the setpoint, and of K_j
};

template <Real Scalar>
struct RiseJudgement {
  Scalar ceiling_rpm;     // 0: no knot
  Scalar gain_a_per_rpm;  // the wood's, 0 for none
};

template <Real Scalar>
constexpr bool valid_rise_input(const RiseWatchInput<Scalar>& in) {
  const auto positive = [](Scalar v) { return is_finite(v) && v > Scalar{0}; };
  return is_finite(in.load_a) && positive(in.seen_rpm) && positive(in.speed_rpm) &&
         positive(in.cycle_s) && positive(in.setpoint_a) && positive(in.kj_a_per_rpm) &&
         positive(in.load_lag_s) && positive(in.margin);
}

// Two pairs a cycle apart: their load, the latest first, and the latest's seen speed.
template <Real Scalar>
RiseJudgement<Scalar> judge_rise(const Scalar (&pair_a)[2], Scalar pair_rpm,
                                 const RiseWatchInput<Scalar>& in) {
  const Scalar predicted_a =
      pair_a[0] + lag_rise_a(pair_a[0], pair_a[1], in.load_lag_s, in.cycle_s);
  const Scalar gain = predicted_a / pair_rpm;
  const Scalar over = Scalar{1} + in.margin;
  if (!(pair_a[0] > in.setpoint_a) || !(predicted_a > over * in.setpoint_a) ||
      !(predicted_a > over * in.kj_a_per_rpm * in.speed_rpm)) {
    return {Scalar{0}, gain};
  }
  return {in.speed_rpm * in.setpoint_a / predicted_a, gain};
}

// On the waveform path's half cycles.
template <Real Scalar>
class LoadRiseWatch {
 public:
  // Out of the cut, or samples lost: the pairs start again.
  void reset() { *this = LoadRiseWatch{}; }

  // The latest pair's gain of the wood [A/rpm], 0 for none yet.
  Scalar wood_gain_a_per_rpm() const { return gain_a_per_rpm_; }

  // One half cycle (in.cycle_s its spacing, a tick): the feed ceiling the values ask for
  // [rpm], or 0 for none.
  Scalar step(const RiseWatchInput<Scalar>& in) {
    if (!valid_rise_input(in)) {
      reset();
      return Scalar{0};
    }
    const Scalar pair_a[2] = {Scalar{0.5} * (in.load_a + last_a_), last_pair_a_};
    const Scalar pair_rpm = Scalar{0.5} * (in.seen_rpm + last_rpm_);
    const bool primed = cycles_ >= 2U;
    last_a_ = in.load_a;
    last_rpm_ = in.seen_rpm;
    last_pair_a_ = pair_a[0];
    cycles_ = cycles_ < 2U ? cycles_ + 1U : cycles_;
    if (!primed) {
      gain_a_per_rpm_ = Scalar{0};
      return Scalar{0};
    }
    const RiseJudgement<Scalar> j = judge_rise(pair_a, pair_rpm, in);
    gain_a_per_rpm_ = j.gain_a_per_rpm;
    return j.ceiling_rpm;
  }

 private:
  Scalar last_a_ = Scalar{0};
  Scalar last_rpm_ = Scalar{0};
  Scalar last_pair_a_ = Scalar{0};
  Scalar gain_a_per_rpm_ = Scalar{0};
  std::uint32_t cycles_ = 0;  // values seen, up to the two a derivative needs
};

// On the transducer's samples, kBlock of them to a cycle: the last 3 blocks of the load
// and the last 2 of the speed, in rings, with running sums. The speed it scales the
// ceiling by is the pair's own: the measure shows the load some 60 ms late, and the
// speed of the moment, while the carriage brakes, would ask for a feed far below the
// knot's (on paper-fig6, down to 11.7 m/min of the oracle's 18.8).
template <Real Scalar, std::uint32_t kBlock>
class SampleRiseWatch {
 public:
  static_assert(kBlock > 0U);
  static constexpr std::uint32_t kLoadRing = 3U * kBlock;
  static constexpr std::uint32_t kSpeedRing = 2U * kBlock;

  // The rings need no clearing: their sums are taken afresh when they have filled again.
  void reset() {
    samples_ = 0;
    load_next_ = 0;
    speed_next_ = 0;
    gain_a_per_rpm_ = Scalar{0};
  }

  Scalar wood_gain_a_per_rpm() const { return gain_a_per_rpm_; }

  // One sample; in.cycle_s is a block's length, and in.speed_rpm is not used.
  Scalar step(const RiseWatchInput<Scalar>& in) {
    if (!valid_rise_input(in)) {
      reset();
      return Scalar{0};
    }
    push(in.load_a, in.seen_rpm);
    if (samples_ < kLoadRing) {
      gain_a_per_rpm_ = Scalar{0};
      return Scalar{0};
    }
    constexpr Scalar kPair = static_cast<Scalar>(kSpeedRing);
    const Scalar pair_a[2] = {recent_a_ / kPair, earlier_a_ / kPair};
    RiseWatchInput<Scalar> judged = in;
    judged.speed_rpm = speed_sum_rpm_ / kPair;
    const RiseJudgement<Scalar> j = judge_rise(pair_a, judged.speed_rpm, judged);
    gain_a_per_rpm_ = j.gain_a_per_rpm;
    return j.ceiling_rpm;
  }

 private:
  // The sums slide by one sample once the rings are full; on each turn of the load ring
  // (and when it first fills) they are taken afresh, so their rounding never builds up.
  void push(Scalar load_a, Scalar seen_rpm) {
    if (samples_ >= kLoadRing) {
      // The slot to write holds the sample kLoadRing ago; the one kSpeedRing ago leaves
      // the recent pair, and the one kBlock ago joins the earlier.
      const Scalar left_a = load_a_[(load_next_ + kBlock) % kLoadRing];
      recent_a_ += load_a - left_a;
      earlier_a_ += load_a_[(load_next_ + kSpeedRing) % kLoadRing] - load_a_[load_next_];
      speed_sum_rpm_ += seen_rpm - rpm_[speed_next_];
    }
    load_a_[load_next_] = load_a;
    rpm_[speed_next_] = seen_rpm;
    load_next_ = (load_next_ + 1U) % kLoadRing;
    speed_next_ = (speed_next_ + 1U) % kSpeedRing;
    samples_ = samples_ < kLoadRing ? samples_ + 1U : samples_;
    if (load_next_ == 0U && samples_ >= kLoadRing) {
      resum();
    }
  }

  // With load_next_ at 0 the ring runs oldest first.
  void resum() {
    recent_a_ = Scalar{0};
    earlier_a_ = Scalar{0};
    speed_sum_rpm_ = Scalar{0};
    for (std::uint32_t k = 0; k < kLoadRing; ++k) {
      recent_a_ += k >= kBlock ? load_a_[k] : Scalar{0};
      earlier_a_ += k < kSpeedRing ? load_a_[k] : Scalar{0};
    }
    for (const Scalar r : rpm_) {
      speed_sum_rpm_ += r;
    }
  }

  Scalar load_a_[kLoadRing] = {};
  Scalar rpm_[kSpeedRing] = {};
  Scalar recent_a_ = Scalar{0};       // the last 2 blocks
  Scalar earlier_a_ = Scalar{0};      // the 2 blocks one block before
  Scalar speed_sum_rpm_ = Scalar{0};  // the last 2 blocks
  std::uint32_t load_next_ = 0;
  std::uint32_t speed_next_ = 0;
  std::uint32_t samples_ = 0;
  Scalar gain_a_per_rpm_ = Scalar{0};
};

}  // namespace control

// True-power sensing: the RMS current, the RMS voltage and the active power of each mains
// cycle, from sample pairs of the phase current and the phase voltage.
//
// A cycle runs from one rising zero crossing of the voltage to the next. Over it, with
// the means removed (the converters' offsets),
//   I = sqrt(mean(i^2) - mean(i)^2),   V = sqrt(mean(v^2) - mean(v)^2),
//   P = mean(v i) - mean(v) mean(i)    (per phase),
// and the current's part in phase with the voltage is P / V: the active current, linear in
// the shaft power whatever the magnetising current does. What is left of the stator
// current, sqrt(I^2 - (P/V)^2), is the reactive part.
//
// A crossing counts only after the voltage has been below -1/4 of the last cycle's peak
// (noise at the crossing cannot split a cycle), and a cycle only if its length is within
// 3/4 to 4/3 of the nominal: a lost or distorted voltage gives no measurement, not a
// wrong one.
#pragma once

#include <cstdint>

#include "control/numeric.hpp"

namespace identification {

using control::Real;

template <Real Scalar>
struct CycleMeasurement {
  Scalar current_rms_a;
  Scalar voltage_rms_v;
  Scalar active_current_a;  // P / V
  Scalar reactive_current_a;
  std::uint32_t samples;
};

template <Real Scalar>
class CycleMeter {
 public:
  explicit constexpr CycleMeter(std::uint32_t nominal_samples_per_cycle)
      : nominal_(nominal_samples_per_cycle) {}

  // One sample pair; true when it closed a valid cycle, which cycle() then holds.
  constexpr bool add(Scalar current_a, Scalar voltage_v) {
    const bool crossing = armed_ && previous_v_ < Scalar{0} && voltage_v >= Scalar{0};
    bool closed = false;
    if (crossing) {
      // The first crossing after a restart only starts a cycle: what came before it was
      // not one.
      closed = started_ && close();
      clear();
      started_ = true;
    }
    armed_ = armed_ || voltage_v < -arm_level_v_;
    previous_v_ = voltage_v;
    sum_i_ += current_a;
    sum_v_ += voltage_v;
    sum_ii_ += current_a * current_a;
    sum_vv_ += voltage_v * voltage_v;
    sum_vi_ += voltage_v * current_a;
    ++count_;
    if (count_ > 2U * nominal_) {
      restart();  // no crossing in two cycles: the voltage is gone
    }
    return closed;
  }

  const CycleMeasurement<Scalar>& cycle() const { return cycle_; }

  // The current converter's offset [A]: the whole cycles' means, filtered over about a
  // second. One cycle's mean carries the noise of its samples, and a half cycle, which
  // must take the offset out (half_cycle_meter.hpp), would carry it as a false rise.
  Scalar current_offset_a() const { return current_offset_a_; }

  // Drops the cycle under way (samples were lost): the next starts at a crossing.
  constexpr void restart() {
    clear();
    started_ = false;
  }

 private:
  constexpr bool close() {
    const bool whole = 4U * count_ >= 3U * nominal_ && 3U * count_ <= 4U * nominal_;
    if (whole) {
      const auto n = static_cast<Scalar>(count_);
      const Scalar mean_i = sum_i_ / n;
      const Scalar mean_v = sum_v_ / n;
      const Scalar ii = control::max(Scalar{0}, sum_ii_ / n - mean_i * mean_i);
      const Scalar vv = control::max(Scalar{0}, sum_vv_ / n - mean_v * mean_v);
      const Scalar vi = sum_vi_ / n - mean_v * mean_i;
      const Scalar current = control::sqrt(ii);
      const Scalar voltage = control::sqrt(vv);
      const Scalar active = voltage > Scalar{0} ? vi / voltage : Scalar{0};
      const Scalar reactive_sq = ii - active * active;
      cycle_ = {current, voltage, active,
                reactive_sq > Scalar{0} ? control::sqrt(reactive_sq) : Scalar{0}, count_};
      current_offset_a_ += (mean_i - current_offset_a_) * kOffsetShare;
      // A sine's peak is sqrt(2) its RMS: arm at a quarter of it.
      arm_level_v_ = Scalar{0.25} * static_cast<Scalar>(1.41421356) * voltage;
    }
    return whole;
  }

  constexpr void clear() {
    sum_i_ = sum_v_ = sum_ii_ = sum_vv_ = sum_vi_ = Scalar{0};
    count_ = 0;
    armed_ = false;
  }

  static constexpr Scalar kOffsetShare = Scalar{1} / Scalar{50};

  std::uint32_t nominal_;
  CycleMeasurement<Scalar> cycle_{};
  Scalar current_offset_a_ = Scalar{0};
  Scalar sum_i_ = Scalar{0};
  Scalar sum_v_ = Scalar{0};
  Scalar sum_ii_ = Scalar{0};
  Scalar sum_vv_ = Scalar{0};
  Scalar sum_vi_ = Scalar{0};
  Scalar previous_v_ = Scalar{0};
  Scalar arm_level_v_ = Scalar{0};
  std::uint32_t count_ = 0;
  bool armed_ = false;
  bool started_ = false;  // the samples since the last crossing began at one
};

}  // namespace identification

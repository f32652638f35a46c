// Analog inputs (ADC) and output (DAC), in raw counts. The scaling to physical units
// belongs to the board (board.hpp), which states it as an AnalogScaling.
#pragma once

#include <cstdint>

#include "hal/status.hpp"

namespace hal {

using Counts = std::uint16_t;

// physical = physical_at_zero + counts * physical_per_count, for counts in [0, max_counts].
// The offset and full scale of a channel are both in it: a bipolar channel has its zero
// at mid-scale, so physical_at_zero is negative.
struct AnalogScaling {
  float physical_at_zero;
  float physical_per_count;
  Counts max_counts;

  constexpr float to_physical(Counts counts) const {
    return physical_at_zero + static_cast<float>(counts) * physical_per_count;
  }
  constexpr float full_scale() const { return to_physical(max_counts); }
  // Nearest count; values beyond the ends give the end counts and set `clipped`. A NaN
  // gives the count nearest to physical zero (mid-scale on a bipolar channel), which is
  // the safe value for a reference, and also sets `clipped`.
  constexpr Counts to_counts(float physical, bool* clipped = nullptr) const {
    const bool not_a_number = physical != physical;
    const float target = not_a_number ? 0.0F : physical;
    const float position = (target - physical_at_zero) / physical_per_count;
    const bool low = position < 0.0F;
    const bool high = position > static_cast<float>(max_counts);
    if (clipped != nullptr) {
      *clipped = not_a_number || low || high;
    }
    if (low) {
      return 0;
    }
    if (high) {
      return max_counts;
    }
    const auto whole = static_cast<Counts>(position);  // position >= 0: truncation is floor
    return position - static_cast<float>(whole) >= 0.5F ? static_cast<Counts>(whole + 1U) : whole;
  }
};

// The two wirings of a converter of `max_counts` steps (2^n - 1), written once for every
// board. Unipolar: 0 at count 0, +full scale at the top count. Bipolar: zero at mid-scale,
// (max_counts + 1) / 2, and -full scale at count 0, so +full scale is one count beyond
// the top (a two's complement range).
constexpr Counts mid_scale(Counts max_counts) {
  return static_cast<Counts>((static_cast<unsigned>(max_counts) + 1U) / 2U);
}
constexpr AnalogScaling unipolar(float full_scale, Counts max_counts) {
  return {0.0F, full_scale / static_cast<float>(max_counts), max_counts};
}
constexpr AnalogScaling bipolar(float full_scale, Counts max_counts) {
  const auto zero_counts = static_cast<float>(mid_scale(max_counts));
  const float per_count = full_scale / zero_counts;
  return {-zero_counts * per_count, per_count, max_counts};
}

class AnalogInput {
 public:
  // One conversion, in counts. Fails if the converter is not running or times out.
  Result<Counts> read() { return do_read(); }

 protected:
  AnalogInput() = default;
  ~AnalogInput() = default;

 private:
  virtual Result<Counts> do_read() = 0;
};

class AnalogOutput {
 public:
  // Counts above the converter's range are refused, not clipped.
  Status write(Counts counts) { return do_write(counts); }

 protected:
  AnalogOutput() = default;
  ~AnalogOutput() = default;

 private:
  virtual Status do_write(Counts counts) = 0;
};

}  // namespace hal

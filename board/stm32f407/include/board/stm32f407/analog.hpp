// ADC1 for the three analog inputs and DAC channel 1 for the current reference.
//
// The ADC converts its injected group (saw current, tachometer, armature current, into
// JDR1..JDR3) on each rising edge of TIM2's TRGO, kAdcLeadUs before every 5 ms tick; no
// software starts a conversion. A read takes the newest completed group. If no group has
// completed for two loop periods the conversions have stopped (timer or ADC dead), and
// a read says so instead of repeating an old sample.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "hal/analog.hpp"
#include "hal/services.hpp"

namespace board::stm32f407 {

class AdcSampler {
 public:
  static constexpr std::size_t kChannels = 3;
  static constexpr hal::Duration kStaleAfter = 2 * kSpeedLoopPeriod;

  explicit constexpr AdcSampler(hal::Clock& clock) : clock_(clock) {}
  // Pins, clock, sample times, the injected sequence and its trigger; the ADC then waits
  // for the loop timer's first edge.
  void start();
  // `index` in the order of kInputs (0 saw current, 1 tachometer, 2 armature current).
  hal::Result<hal::Counts> read(std::size_t index);

  static constexpr const AnalogPin* kInputs[kChannels] = {&kSawCurrentInput, &kTachometerInput,
                                                          &kArmatureCurrentInput};

 private:
  hal::Clock& clock_;
  hal::Counts latest_[kChannels] = {};
  hal::Instant latched_at_{};
  bool have_sample_ = false;
  bool started_ = false;
};

class AdcInput final : public hal::AnalogInput {
 public:
  constexpr AdcInput(AdcSampler& sampler, std::size_t index) : sampler_(sampler), index_(index) {}

 private:
  hal::Result<hal::Counts> do_read() override { return sampler_.read(index_); }

  AdcSampler& sampler_;
  std::size_t index_;
};

// DAC channel 1, 12-bit right-aligned, output buffer on (it drives the isolation amplifier's
// input), written directly without a trigger: the value is on the pin one APB1 cycle later.
class DacOutput final : public hal::AnalogOutput {
 public:
  void start();

 private:
  hal::Status do_write(hal::Counts counts) override;

  bool started_ = false;
};

}  // namespace board::stm32f407

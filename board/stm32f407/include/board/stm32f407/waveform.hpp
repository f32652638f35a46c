// The waveform converter: ADC2 converts the saw motor's phase current and phase voltage
// (regular scan, ranks 1 and 2) on every update event of TIM3, 2 kHz, and DMA2 stream 2
// (channel 1, RM0090 table 43) moves each result into a ring of kWaveformRingPairs pairs,
// circular, for as long as the board runs. No interrupt: read() finds the DMA's place
// from NDTR and copies what came since the last call (waveform_ring.hpp: the arithmetic
// and the overrun rule). On an overrun it stops the timer, the ADC and the stream and
// starts them again on an empty ring. There is one ADC2 and one ring (waveform.cpp), so
// one sampler.
//
// ADC2 on its own, not dual simultaneous mode with ADC1: dual mode would make ADC1 the
// master, rework its injected group (the 5 ms sampler's, triggered by TIM2 TRGO) and
// share ADC_CCR's MULTI and DMA fields with it, so a change to either converter could
// break the other. The price of one converter for both channels is the 1.9 us between
// the two samples of a pair, 0.03 degrees at 50 Hz (board.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/waveform_ring.hpp"
#include "hal/services.hpp"
#include "hal/waveform.hpp"

namespace board::stm32f407 {

class WaveformSampler final : public hal::WaveformInput {
 public:
  // No new pair for this long (four periods): the trigger or the converter has stopped.
  static constexpr hal::Duration kStaleAfter = 4 * kWaveformPeriod;

  explicit constexpr WaveformSampler(hal::Clock& clock) : clock_(clock) {}
  // Pins, clocks, TIM3, ADC2 and the DMA stream, then the trigger runs: the first pair
  // comes one period later. TIM3 stops while a debugger halts the core.
  void start();

 private:
  // From one context only (the 5 ms loop). Before start(), and after a restart that
  // failed (tried again at every read), the converter is unavailable.
  hal::Result<std::size_t> do_read(hal::WaveformSample* out, std::size_t capacity) override;
  // The trigger, the converter and the stream stopped, then started again on an empty
  // ring. False if the stream did not stop in its bounded wait.
  bool restart();

  hal::Clock& clock_;
  RingCursor cursor_{};
  hal::Instant last_progress_{};
  bool started_ = false;
  bool running_ = false;
};

}  // namespace board::stm32f407

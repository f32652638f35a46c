#include "board/stm32f407/waveform.hpp"

#include "board/cortex_m/core.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/wait.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::write32;
namespace adc2 = reg::adc2;
namespace dma = reg::dma;
namespace tim = reg::tim;

constexpr cortex_m::Address kStream = dma::stream(kWaveformDmaStream);
constexpr cortex_m::Address kTim3 = tim::kTim3;
constexpr unsigned kFlagShift = dma::flag_shift(kWaveformDmaStream);
constexpr std::uint32_t kCountsMask = 0x0FFFU;
// A stream lets go once the transfer under way is done, a few bus cycles in direct mode.
constexpr std::uint32_t kStreamStopBudgetUs = 10U;

// The DMA's target: pairs of half-words, current then voltage. In .bss, outside the
// sampler (whose vtable pointer puts it in .data, with a copy in flash), and in the
// linker script's RAM, not the CCM RAM, which the DMA cannot reach.
// NOLINTNEXTLINE(cppcoreguidelines-avoid-non-const-global-variables): the DMA writes it
alignas(4) volatile hal::Counts ring[kWaveformDmaItems];

void enable_clocks() {
  cortex_m::set_bits32(reg::rcc::kAhb1enr, reg::rcc::kAhb1Dma2);
  cortex_m::set_bits32(reg::rcc::kApb1enr, reg::rcc::kApb1Tim3);
  cortex_m::set_bits32(reg::rcc::kApb2enr, reg::rcc::kApb2Adc2);
  static_cast<void>(read32(reg::rcc::kApb2enr));  // the clocks are on after a read back
}

// TIM3 at the timer clock, overflowing every period, TRGO on the update event; stopped.
// The UG that loads the prescaler also pulses TRGO, before ADC2 listens to it.
void configure_trigger() {
  write32(kTim3 + tim::kCr1, 0U);
  write32(kTim3 + tim::kPsc, kWaveformTimer.value.psc);
  write32(kTim3 + tim::kArr, kWaveformTimer.value.arr);
  write32(kTim3 + tim::kEgr, tim::kEgrUg);
  write32(kTim3 + tim::kSr, 0U);
  write32(kTim3 + tim::kCr2, tim::kMmsUpdate << tim::kCr2MmsShift);
}

// ADC2 off, with its sequence and sample times. ADCCLK's prescaler is common to the three
// ADCs: the AdcSampler writes the same value.
void configure_converter() {
  write32(reg::adc::kCcr, cortex_m::with_field(read32(reg::adc::kCcr), reg::adc::kCcrAdcpreShift,
                                               2U, kAdcDivider / 2U - 1U));
  write32(adc2::kCr2, 0U);
  write32(adc2::kCr1, kWaveformAdcCr1);
  write32(adc2::kSmpr1, kWaveformSampleTimes.value.smpr1);
  write32(adc2::kSmpr2, kWaveformSampleTimes.value.smpr2);
  write32(adc2::kSqr1, kWaveformSequence.value.sqr1);
  write32(adc2::kSqr2, kWaveformSequence.value.sqr2);
  write32(adc2::kSqr3, kWaveformSequence.value.sqr3);
}

}  // namespace

void WaveformSampler::start() {
  configure_analog(kPhaseCurrentInput.pin);
  configure_analog(kPhaseVoltageInput.pin);
  enable_clocks();
  // A halted core reads nothing: without the freeze the ring would overrun at each halt.
  cortex_m::set_bits32(reg::dbgmcu::kApb1Fz, reg::dbgmcu::kTim3Stop);
  configure_trigger();
  configure_converter();
  started_ = true;
  running_ = restart();
}

bool WaveformSampler::restart() {
  // No trigger while the parts stop. ADON off drops ADC2's DMA requests and puts the
  // sequence back at rank 1, so the first conversion after the restart is a current.
  cortex_m::clear_bits32(kTim3 + tim::kCr1, tim::kCr1Cen);
  write32(adc2::kCr2, 0U);
  cortex_m::clear_bits32(kStream + dma::kSxCr, dma::kCrEn);
  if (!wait_for(kStream + dma::kSxCr, dma::kCrEn, 0U, polls_for(kStreamStopBudgetUs, kSysclkHz))) {
    return false;
  }
  // A stream starts only with its flags clear (RM0090, the stream configuration
  // procedure), the error flags included.
  write32(dma::flag_clear(kWaveformDmaStream), dma::kFlagsAll << kFlagShift);
  write32(kStream + dma::kSxNdtr, kWaveformDmaItems);
  write32(kStream + dma::kSxPar, adc2::kDr);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the DMA takes an address
  const auto ring_address = reinterpret_cast<std::uintptr_t>(ring);
  write32(kStream + dma::kSxM0ar, static_cast<std::uint32_t>(ring_address));
  write32(kStream + dma::kSxCr, kWaveformDmaCr);
  write32(kStream + dma::kSxCr, kWaveformDmaCr | dma::kCrEn);
  write32(adc2::kSr, 0U);  // OVR and the end-of-conversion flags
  // ADC2 powers up in t_STAB (3 us); the first trigger is a whole period away.
  write32(adc2::kCr2, kWaveformAdcCr2);
  write32(kTim3 + tim::kCnt, 0U);
  cortex_m::set_bits32(kTim3 + tim::kCr1, tim::kCr1Cen);
  cursor_ = {};
  last_progress_ = clock_.now();
  return true;
}

hal::Result<std::size_t> WaveformSampler::do_read(hal::WaveformSample* out, std::size_t capacity) {
  if (!started_ || !running_) {
    if (started_) {
      running_ = restart();
    }
    return {0U, hal::Status::unavailable};
  }
  // The flags before NDTR (waveform_ring.hpp says why).
  const std::uint32_t flags =
      (read32(dma::status(kWaveformDmaStream)) >> kFlagShift) & dma::kFlagsAll;
  const RingSnapshot snapshot{read32(kStream + dma::kSxNdtr), flags,
                              (read32(adc2::kSr) & reg::adc::kSrOvr) != 0U,
                              (read32(kStream + dma::kSxCr) & dma::kCrEn) != 0U};
  const hal::Result<RingCursor> next = ring_advance(cursor_, snapshot, kWaveformRingPairs);
  if (!next.ok()) {
    running_ = restart();
    return {0U, hal::Status::overrun};
  }
  write32(dma::flag_clear(kWaveformDmaStream), (flags & kRingBoundaryFlags) << kFlagShift);
  const hal::Instant now = clock_.now();
  if (next.value.unread_pairs > cursor_.unread_pairs) {
    last_progress_ = now;
  }
  const RingTake take = ring_take(next.value, out == nullptr ? 0U : capacity, kWaveformRingPairs);
  for (std::uint32_t i = 0U; i < take.pairs; ++i) {
    const std::uint32_t pair = (take.first_pair + i) % kWaveformRingPairs;
    out[i] = {static_cast<hal::Counts>(ring[2U * pair] & kCountsMask),
              static_cast<hal::Counts>(ring[2U * pair + 1U] & kCountsMask)};
  }
  cursor_ = take.rest;
  const bool stalled = now - last_progress_ > kStaleAfter;
  return {take.pairs, stalled && take.pairs == 0U ? hal::Status::unavailable : hal::Status::ok};
}

}  // namespace board::stm32f407

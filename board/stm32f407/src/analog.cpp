#include "board/stm32f407/analog.hpp"

#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::with_field;
using cortex_m::write32;
namespace adc = reg::adc;

constexpr std::uint32_t kCountsMask = 0x0FFFU;

// Sample time of one channel: SMPR1 holds channels 10..18, SMPR2 channels 0..9, three
// bits each.
void set_sample_time(std::uint32_t channel, std::uint32_t code) {
  const cortex_m::Address smpr = channel >= 10U ? adc::kSmpr1 : adc::kSmpr2;
  const unsigned shift = 3U * (channel % 10U);
  write32(smpr, with_field(read32(smpr), shift, 3U, code));
}

}  // namespace

void AdcSampler::start() {
  for (const AnalogPin* input : kInputs) {
    configure_analog(input->pin);
  }
  cortex_m::set_bits32(reg::rcc::kApb2enr, reg::rcc::kApb2Adc1);
  static_cast<void>(read32(reg::rcc::kApb2enr));

  // ADCCLK = PCLK2 / 4 = 21 MHz (ADCPRE code = divider / 2 - 1).
  write32(adc::kCcr,
          with_field(read32(adc::kCcr), adc::kCcrAdcpreShift, 2U, kAdcDivider / 2U - 1U));
  write32(adc::kCr1, adc::kCr1Scan);  // 12-bit, scan the whole injected group
  for (const AnalogPin* input : kInputs) {
    set_sample_time(input->channel, kAdcSample.value);
  }
  // With fewer than four conversions the injected sequence ends at JSQ4 (RM0090 13.13.12):
  // three channels sit in JSQ2..JSQ4 and their results land in JDR1..JDR3.
  std::uint32_t jsqr = (kChannels - 1U) << adc::kJsqrJlShift;
  for (std::size_t i = 0; i < kChannels; ++i) {
    const auto slot = static_cast<unsigned>(4U - kChannels + i);  // JSQ2, JSQ3, JSQ4 (0-based 1..3)
    jsqr |= static_cast<std::uint32_t>(kInputs[i]->channel) << (5U * slot);
  }
  write32(adc::kJsqr, jsqr);
  write32(adc::kSr, 0U);
  write32(adc::kCr2, (adc::kJextselTim2Trgo << adc::kCr2JextselShift) |
                         (adc::kJextenRising << adc::kCr2JextenShift) | adc::kCr2Adon);
  have_sample_ = false;
  started_ = true;
}

hal::Result<hal::Counts> AdcSampler::read(std::size_t index) {
  if (!started_ || index >= kChannels) {
    return {0, started_ ? hal::Status::out_of_range : hal::Status::unavailable};
  }
  const hal::Instant now = clock_.now();
  // JEOC is set when the group completes and stays set until cleared. The group completes
  // kAdcLeadUs before the tick and the next one 5 ms later, so the three results are
  // never mid-update while they are copied here.
  if ((read32(adc::kSr) & adc::kSrJeoc) != 0U) {
    for (std::size_t i = 0; i < kChannels; ++i) {
      latest_[i] = static_cast<hal::Counts>(read32(adc::kJdr1 + 4U * i) & kCountsMask);
    }
    write32(adc::kSr, ~adc::kSrJeoc);  // flags clear on 0, ignore 1
    latched_at_ = now;
    have_sample_ = true;
  }
  const bool stale = !have_sample_ || now - latched_at_ > kStaleAfter;
  return {latest_[index], stale ? hal::Status::unavailable : hal::Status::ok};
}

void DacOutput::start() {
  configure_analog(kDriveReferenceOutput.pin);  // RM0090 14.2: the pin in analog mode
  cortex_m::set_bits32(reg::rcc::kApb1enr, reg::rcc::kApb1Dac);
  static_cast<void>(read32(reg::rcc::kApb1enr));
  cortex_m::set_bits32(reg::dac::kCr, reg::dac::kCrEn1);
  started_ = true;
}

hal::Status DacOutput::do_write(hal::Counts counts) {
  if (!started_) {
    return hal::Status::unavailable;
  }
  if (counts > kConverterMaxCounts) {
    return hal::Status::out_of_range;  // refused, not clipped (hal/analog.hpp)
  }
  write32(reg::dac::kDhr12r1, counts);
  return hal::Status::ok;
}

}  // namespace board::stm32f407

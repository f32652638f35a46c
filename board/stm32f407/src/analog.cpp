#include "board/stm32f407/analog.hpp"

#include "board/stm32f407/adc_packing.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::with_field;
using cortex_m::write32;
namespace adc = reg::adc;

constexpr std::uint32_t kCountsMask = 0x0FFFU;

// The injected sequence in the order of kInputs, and every input's sample time (the
// other channels keep their reset value, 0).
constexpr hal::Result<std::uint32_t> injected_sequence() {
  std::uint8_t channels[AdcSampler::kChannels] = {};
  for (std::size_t i = 0; i < AdcSampler::kChannels; ++i) {
    channels[i] = AdcSampler::kInputs[i]->channel;
  }
  return adc_jsqr(channels, AdcSampler::kChannels);
}
constexpr hal::Result<AdcSampleTimes> sample_times() {
  hal::Result<AdcSampleTimes> times{{0U, 0U}, hal::Status::ok};
  for (const AnalogPin* input : AdcSampler::kInputs) {
    if (times.ok()) {
      times = adc_with_sample_time(times.value, input->channel, kAdcSample.value);
    }
  }
  return times;
}
constexpr hal::Result<std::uint32_t> kJsqr = injected_sequence();
constexpr hal::Result<AdcSampleTimes> kSampleTimes = sample_times();
static_assert(kJsqr.ok() && kSampleTimes.ok(), "channels and codes within RM0090's fields");

// The DAC's code for 0 A, on the pin from the moment the channel is enabled.
constexpr hal::Counts kDacZeroCounts = hal::mid_scale(kConverterMaxCounts);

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
  write32(adc::kSmpr1, kSampleTimes.value.smpr1);
  write32(adc::kSmpr2, kSampleTimes.value.smpr2);
  write32(adc::kJsqr, kJsqr.value);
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
  // Mid-scale before the enable: the output comes up at 0 A, not at the DHR's reset 0
  // (-100 A, which the buffered output cannot even reach; board.hpp).
  write32(reg::dac::kDhr12r1, kDacZeroCounts);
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

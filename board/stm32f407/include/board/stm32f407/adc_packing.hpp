// The ADC register values the samplers program, packed from channel numbers and sample
// time codes: the injected sequence (ADC_JSQR), the regular sequence (ADC_SQR1..3) and
// the sample times (ADC_SMPR1/2). Pure
// constexpr, so the driver's values are computed at compile time and the host tests
// check the packing against RM0090's field layout.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/registers.hpp"
#include "hal/status.hpp"

namespace board::stm32f407 {

inline constexpr std::size_t kMaxInjectedChannels = 4U;
inline constexpr std::uint32_t kMaxSampleCode = 7U;

// ADC_JSQR (RM0090 13.13.12): JL [21:20] is the number of conversions less one, and with
// fewer than four the sequence is the last JL + 1 slots, so three channels sit in
// JSQ2..JSQ4 (five bits each from JSQ1 [4:0]). The results land in JDR1.. in sequence
// order. Refuses no channel, more than four, or a channel beyond 18.
constexpr hal::Result<std::uint32_t> adc_jsqr(const std::uint8_t* channels, std::size_t count) {
  if (channels == nullptr || count == 0U || count > kMaxInjectedChannels) {
    return {0U, hal::Status::out_of_range};
  }
  std::uint32_t jsqr = static_cast<std::uint32_t>(count - 1U) << reg::adc::kJsqrJlShift;
  for (std::size_t i = 0; i < count; ++i) {
    if (channels[i] > reg::adc::kMaxChannel) {
      return {0U, hal::Status::out_of_range};
    }
    const auto slot = static_cast<unsigned>(kMaxInjectedChannels - count + i);
    jsqr |= static_cast<std::uint32_t>(channels[i]) << (reg::adc::kJsqrSlotBits * slot);
  }
  return {jsqr, hal::Status::ok};
}

// ADC_SQR1..3 (RM0090 13.13.9 .. 13.13.11): L [23:20] of SQR1 is the number of
// conversions less one; rank r (1..16) is five bits in SQR3 for ranks 1..6, SQR2 for
// 7..12, SQR1 for 13..16, from bit 0. Refuses no channel, more than 16, or one beyond 18.
struct AdcRegularSequence {
  std::uint32_t sqr1;
  std::uint32_t sqr2;
  std::uint32_t sqr3;
};

constexpr hal::Result<AdcRegularSequence> adc_regular_sequence(const std::uint8_t* channels,
                                                               std::size_t count) {
  if (channels == nullptr || count == 0U || count > reg::adc::kMaxRegularChannels) {
    return {{0U, 0U, 0U}, hal::Status::out_of_range};
  }
  AdcRegularSequence s{static_cast<std::uint32_t>(count - 1U) << reg::adc::kSqr1LShift, 0U, 0U};
  for (std::size_t i = 0; i < count; ++i) {
    if (channels[i] > reg::adc::kMaxChannel) {
      return {{0U, 0U, 0U}, hal::Status::out_of_range};
    }
    const auto slot = static_cast<unsigned>(i % reg::adc::kSqrSlotsPerReg);
    const std::uint32_t field = static_cast<std::uint32_t>(channels[i])
                                << (reg::adc::kSqrSlotBits * slot);
    std::uint32_t& sqr = i < reg::adc::kSqrSlotsPerReg        ? s.sqr3
                         : i < 2U * reg::adc::kSqrSlotsPerReg ? s.sqr2
                                                              : s.sqr1;
    sqr |= field;
  }
  return {s, hal::Status::ok};
}

// ADC_SMPR1 holds channels 10..18, ADC_SMPR2 channels 0..9, three bits per channel from
// bit 0 (RM0090 13.13.4, 13.13.5).
struct AdcSampleTimes {
  std::uint32_t smpr1;
  std::uint32_t smpr2;
};

// `times` with one channel's sample time code replaced; refuses a channel beyond 18 or a
// code beyond 7 (and returns `times` unchanged).
constexpr hal::Result<AdcSampleTimes> adc_with_sample_time(AdcSampleTimes times,
                                                           std::uint32_t channel,
                                                           std::uint32_t code) {
  if (channel > reg::adc::kMaxChannel || code > kMaxSampleCode) {
    return {times, hal::Status::out_of_range};
  }
  constexpr std::uint32_t kChannelsPerRegister = 10U;
  const unsigned shift = reg::adc::kSmprBits * (channel % kChannelsPerRegister);
  const std::uint32_t mask = kMaxSampleCode << shift;
  std::uint32_t& smpr = channel >= kChannelsPerRegister ? times.smpr1 : times.smpr2;
  smpr = (smpr & ~mask) | (code << shift);
  return {times, hal::Status::ok};
}

}  // namespace board::stm32f407

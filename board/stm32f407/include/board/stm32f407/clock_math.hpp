// The chip-independent arithmetic behind the STM32F407 drivers: PLL and bus clocks, flash
// wait states, USART baud divisor, timer prescaler and period, IWDG prescaler and reload,
// ADC clock and sample time, and bounded-wait poll counts. Pure constexpr functions with
// no register access, so the host tests check the very numbers the drivers program.
// Limits from RM0090 (reference manual) and DS8626 (STM32F407 datasheet).
#pragma once

#include <cstdint>

#include "hal/status.hpp"

namespace board::stm32f407 {

inline constexpr std::uint32_t kHzPerMhz = 1000000U;

// --- PLL (RM0090 6.3.2 RCC_PLLCFGR) ------------------------------------------------
struct PllConfig {
  std::uint32_t m;  // input divider, 2..63
  std::uint32_t n;  // VCO multiplier, 50..432
  std::uint32_t p;  // SYSCLK divider, 2, 4, 6 or 8
  std::uint32_t q;  // USB/SDIO divider, 2..15
};

struct PllClocks {
  std::uint32_t vco_input_hz;
  std::uint32_t vco_hz;
  std::uint32_t sysclk_hz;
  std::uint32_t usb_hz;  // must be 48 MHz for USB OTG FS, and never above it
};

constexpr PllClocks pll_clocks(std::uint32_t source_hz, PllConfig c) {
  const std::uint32_t in = source_hz / c.m;
  const std::uint32_t vco = in * c.n;
  return {in, vco, vco / c.p, vco / c.q};
}

inline constexpr std::uint32_t kVcoInputMinHz = 1000000U;
inline constexpr std::uint32_t kVcoInputMaxHz = 2000000U;
inline constexpr std::uint32_t kVcoMinHz = 100000000U;
inline constexpr std::uint32_t kVcoMaxHz = 432000000U;
inline constexpr std::uint32_t kSysclkMaxHz = 168000000U;
inline constexpr std::uint32_t kUsbMaxHz = 48000000U;

constexpr bool pll_valid(std::uint32_t source_hz, PllConfig c) {
  if (c.m < 2U || c.m > 63U || c.n < 50U || c.n > 432U || c.q < 2U || c.q > 15U) {
    return false;
  }
  if (c.p != 2U && c.p != 4U && c.p != 6U && c.p != 8U) {
    return false;
  }
  const PllClocks k = pll_clocks(source_hz, c);
  return source_hz % c.m == 0U && k.vco_input_hz >= kVcoInputMinHz &&
         k.vco_input_hz <= kVcoInputMaxHz && k.vco_hz >= kVcoMinHz && k.vco_hz <= kVcoMaxHz &&
         k.sysclk_hz <= kSysclkMaxHz && k.usb_hz <= kUsbMaxHz;
}

// RCC_PLLCFGR: PLLM [5:0], PLLN [14:6], PLLP [17:16] as p/2 - 1, PLLSRC [22], PLLQ [27:24].
// `keep` is the register's current value: its reserved bits must keep their reset value.
constexpr std::uint32_t pllcfgr_value(std::uint32_t keep, PllConfig c, bool from_hse) {
  constexpr std::uint32_t kFieldMask = 0x0F437FFFU;
  return (keep & ~kFieldMask) | c.m | (c.n << 6U) | (((c.p / 2U) - 1U) << 16U) |
         ((from_hse ? 1U : 0U) << 22U) | (c.q << 24U);
}

// RM0090 table 10, 2.7-3.6 V: one wait state per started 30 MHz of HCLK beyond the first.
constexpr std::uint32_t flash_wait_states(std::uint32_t hclk_hz) {
  constexpr std::uint32_t kHzPerWaitState = 30000000U;
  return (hclk_hz + kHzPerWaitState - 1U) / kHzPerWaitState - 1U;
}

// RCC_CFGR PPRE codes: 0xx /1, 100 /2, 101 /4, 110 /8, 111 /16.
constexpr std::uint32_t apb_prescaler_code(std::uint32_t divider) {
  switch (divider) {
    case 2U:
      return 4U;
    case 4U:
      return 5U;
    case 8U:
      return 6U;
    case 16U:
      return 7U;
    default:
      return 0U;
  }
}
// A timer on a divided APB bus runs at twice the bus clock (RM0090 6.2, "timer clocks").
constexpr std::uint32_t timer_clock_hz(std::uint32_t apb_hz, std::uint32_t apb_divider) {
  return apb_divider == 1U ? apb_hz : 2U * apb_hz;
}

// --- USART baud rate, oversampling by 16 (RM0090 30.3.4) ----------------------------
// USARTDIV x 16 is exactly the BRR value (mantissa << 4 | fraction), so the nearest
// divisor is a rounded division.
struct BaudSetting {
  std::uint32_t brr;
  std::uint32_t actual_baud;
  std::int32_t error_ppm;  // (actual - wanted) / wanted
};

constexpr hal::Result<BaudSetting> usart_baud(std::uint32_t pclk_hz, std::uint32_t baud) {
  if (baud == 0U) {
    return {{0U, 0U, 0}, hal::Status::out_of_range};
  }
  const std::uint32_t brr = (pclk_hz + baud / 2U) / baud;
  if (brr < 16U || brr > 0xFFFFU) {  // mantissa 1..4095
    return {{brr, 0U, 0}, hal::Status::out_of_range};
  }
  const std::uint32_t actual = (pclk_hz + brr / 2U) / brr;
  const std::int64_t diff = static_cast<std::int64_t>(actual) - static_cast<std::int64_t>(baud);
  return {{brr, actual, static_cast<std::int32_t>(diff * 1000000 / baud)}, hal::Status::ok};
}

// --- General-purpose timers -------------------------------------------------------
// The counter ticks at `tick_hz` (PSC + 1 divides the timer clock) and overflows every
// ARR + 1 ticks. Only exact settings are accepted: a loop period that is a few ppm off
// would drift against the firmware's assumption of exactly 5 ms.
struct TimerSetting {
  std::uint32_t psc;
  std::uint32_t arr;
};

constexpr hal::Result<TimerSetting> periodic_timer(std::uint32_t timer_hz, std::uint32_t tick_hz,
                                                   std::int64_t period_us, unsigned counter_bits) {
  if (tick_hz == 0U || timer_hz % tick_hz != 0U || timer_hz / tick_hz > 65536U || period_us <= 0) {
    return {{0U, 0U}, hal::Status::out_of_range};
  }
  const std::uint64_t scaled = static_cast<std::uint64_t>(period_us) * tick_hz;
  const std::uint64_t max_ticks = counter_bits >= 32U ? (1ULL << 32U) : (1ULL << counter_bits);
  if (scaled % kHzPerMhz != 0U || scaled / kHzPerMhz > max_ticks) {
    return {{0U, 0U}, hal::Status::out_of_range};
  }
  const auto ticks = static_cast<std::uint32_t>(scaled / kHzPerMhz - 1U);
  return {{timer_hz / tick_hz - 1U, ticks}, hal::Status::ok};
}

// The period a setting gives, in nanoseconds (exact for the settings above).
constexpr std::uint64_t timer_period_ns(std::uint32_t timer_hz, TimerSetting s) {
  return (static_cast<std::uint64_t>(s.psc) + 1U) * (static_cast<std::uint64_t>(s.arr) + 1U) *
         1000000000ULL / timer_hz;
}

// --- Independent watchdog (RM0090 21.3) ------------------------------------------
// Timeout = 4 x 2^PR x (RLR + 1) / f_LSI. The smallest prescaler whose 12-bit reload
// reaches the timeout gives the finest resolution.
struct WatchdogSetting {
  std::uint32_t pr;      // 0..6: divider 4 << pr
  std::uint32_t reload;  // 0..4095
};

constexpr std::uint32_t iwdg_divider(std::uint32_t pr) {
  return 4U << pr;
}

constexpr hal::Result<WatchdogSetting> iwdg_setting(std::int64_t timeout_us, std::uint32_t lsi_hz) {
  if (timeout_us <= 0 || lsi_hz == 0U) {
    return {{0U, 0U}, hal::Status::out_of_range};
  }
  for (std::uint32_t pr = 0U; pr <= 6U; ++pr) {
    const std::uint64_t divider_us = static_cast<std::uint64_t>(iwdg_divider(pr)) * kHzPerMhz;
    const std::uint64_t counts =
        (static_cast<std::uint64_t>(timeout_us) * lsi_hz + divider_us / 2U) / divider_us;
    if (counts >= 1U && counts <= 4096U) {
      return {{pr, static_cast<std::uint32_t>(counts - 1U)}, hal::Status::ok};
    }
  }
  return {{0U, 0U}, hal::Status::out_of_range};
}

constexpr std::int64_t iwdg_timeout_us(WatchdogSetting s, std::uint32_t lsi_hz) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(iwdg_divider(s.pr)) *
                                   (s.reload + 1U) * kHzPerMhz / lsi_hz);
}

// --- ADC (RM0090 13.3.5, DS8626 table "ADC characteristics") ------------------------
// ADCCLK = PCLK2 / (2, 4, 6, 8), at most 36 MHz at 2.4-3.6 V.
inline constexpr std::uint32_t kAdcClockMaxHz = 36000000U;
constexpr std::uint32_t adc_prescaler(std::uint32_t pclk2_hz) {
  for (std::uint32_t divider = 2U; divider <= 8U; divider += 2U) {
    if (pclk2_hz / divider <= kAdcClockMaxHz) {
      return divider;
    }
  }
  return 0U;
}

// The sample-and-hold capacitor must settle to 1/4 LSB at 12 bits through the source
// and switch resistance: t >= (R_source + R_adc) x C_adc x ln(2^14).
inline constexpr std::uint32_t kAdcSampleCycles[8] = {3U, 15U, 28U, 56U, 84U, 112U, 144U, 480U};
inline constexpr std::uint32_t kAdcConversionCycles = 12U;  // successive approximation, 12 bit
inline constexpr std::uint32_t kAdcSwitchOhm = 6000U;       // R_ADC, datasheet maximum
inline constexpr std::uint32_t kAdcCapacitancePf = 7U;      // C_ADC 4 pF + pin and pad, rounded up
inline constexpr std::uint32_t kLn2Pow14Milli = 9704U;      // ln(2^14) = 9.704

constexpr std::uint64_t adc_settle_ps(std::uint32_t source_ohm) {
  return static_cast<std::uint64_t>(source_ohm + kAdcSwitchOhm) * kAdcCapacitancePf *
         kLn2Pow14Milli / 1000U;
}

// SMPx code (0..7) of the shortest sample time that settles, or out_of_range.
constexpr hal::Result<std::uint32_t> adc_sample_code(std::uint32_t adc_hz,
                                                     std::uint32_t source_ohm) {
  const std::uint64_t needed_ps = adc_settle_ps(source_ohm);
  for (std::uint32_t code = 0U; code < 8U; ++code) {
    const std::uint64_t sample_ps = kAdcSampleCycles[code] * 1000000000000ULL / adc_hz;
    if (sample_ps >= needed_ps) {
      return {code, hal::Status::ok};
    }
  }
  return {7U, hal::Status::out_of_range};
}

constexpr std::uint32_t adc_sequence_ns(std::uint32_t adc_hz, std::uint32_t code,
                                        std::uint32_t channels) {
  const std::uint64_t cycles =
      static_cast<std::uint64_t>(kAdcSampleCycles[code] + kAdcConversionCycles) * channels;
  return static_cast<std::uint32_t>(cycles * 1000000000ULL / adc_hz);
}

// --- Bounded waits before the timers run -------------------------------------------
// A poll (volatile load, test, branch) takes at least this many core cycles, so this
// many polls last at least `budget_us` at `core_hz`.
inline constexpr std::uint32_t kMinCyclesPerPoll = 4U;
constexpr std::uint32_t polls_for(std::uint32_t budget_us, std::uint32_t core_hz) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(budget_us) * (core_hz / kHzPerMhz) /
                                    kMinCyclesPerPoll);
}

}  // namespace board::stm32f407

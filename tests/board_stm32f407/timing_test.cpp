// Baud rate, loop timer, ADC timing and watchdog arithmetic of the STM32F407 board.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/clock_math.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Usart, Brr115200At42MhzWithinOnePercent) {
  const hal::Result<BaudSetting> b = usart_baud(42000000U, 115200U);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.value.brr, 365U);  // USARTDIV 22.8125: mantissa 22, fraction 13
  EXPECT_EQ(b.value.brr >> 4U, 22U);
  EXPECT_EQ(b.value.brr & 0xFU, 13U);
  const double error = (42e6 / b.value.brr - 115200.0) / 115200.0;
  EXPECT_LT(std::abs(error), 0.01);
  EXPECT_LT(std::abs(b.value.error_ppm), 10000);
  EXPECT_EQ(b.value.brr, kLinkBaud.value.brr);  // what the driver programs
}

TEST(Stm32f407Usart, ImpossibleRatesRefused) {
  EXPECT_FALSE(usart_baud(42000000U, 0U).ok());
  EXPECT_FALSE(usart_baud(42000000U, 3000000U).ok());  // divisor below 16
  EXPECT_FALSE(usart_baud(42000000U, 300U).ok());      // mantissa beyond 12 bits
}

TEST(Stm32f407Timer, SpeedLoopIsExactly5Ms) {
  const hal::Result<TimerSetting> t =
      periodic_timer(kApb1TimerHz, kLoopTimerTickHz, kSpeedLoopPeriod.count_us(), 32U);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.value.psc, 83U);    // 84 MHz / 84 = 1 MHz
  EXPECT_EQ(t.value.arr, 4999U);  // 5000 ticks
  EXPECT_EQ(timer_period_ns(kApb1TimerHz, t.value), 5000000U);
}

TEST(Stm32f407Timer, LoadLoopIsEveryEighthTick) {
  EXPECT_EQ(kLoadLoopPeriod, kLoadLoopDivider * kSpeedLoopPeriod);
  EXPECT_EQ(kLoadLoopDivider, 8U);
  EXPECT_LT(kLoadLoopPriority, 0x100U);
  EXPECT_GT(kLoadLoopPriority, kSpeedLoopPriority);  // a larger number is preempted
}

TEST(Stm32f407Timer, InexactOrTooLongPeriodsRefused) {
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 5000000U, 5000, 32U).ok());  // 84 / 5 not whole
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 3000U, 5001, 32U).ok());     // 15.003 ticks
  EXPECT_TRUE(periodic_timer(kApb1TimerHz, 3000U, 5000, 32U).ok());      // 15 ticks
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 70000, 16U).ok());  // > 2^16 ticks
  EXPECT_TRUE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 65536, 16U).ok());
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 0, 32U).ok());
}

TEST(Stm32f407Adc, SampleTimeSettlesTheSource) {
  ASSERT_TRUE(kAdcSample.ok());
  const std::uint32_t cycles = kAdcSampleCycles[kAdcSample.value];
  const double sample_s = cycles / static_cast<double>(kAdcHz);
  // (10 k + 6 k) x 7 pF x ln(2^14) = 1.09 us.
  const double needed_s = (10000.0 + 6000.0) * 7e-12 * 9.704;
  EXPECT_GE(sample_s, needed_s);
  // ... and the next shorter time would not.
  ASSERT_GT(kAdcSample.value, 0U);
  EXPECT_LT(kAdcSampleCycles[kAdcSample.value - 1U] / static_cast<double>(kAdcHz), needed_s);
  EXPECT_EQ(cycles, 28U);
  EXPECT_EQ(kAdcHz, 21000000U);
  // Three conversions well inside the lead before the tick.
  EXPECT_LT(adc_sequence_ns(kAdcHz, kAdcSample.value, 3U), kAdcLeadUs * 1000U);
  EXPECT_FALSE(adc_sample_code(kAdcHz, 10000000U).ok());  // 10 MOhm cannot be sampled
}

TEST(Stm32f407Watchdog, HundredMsAtTypicalLsi) {
  const hal::Result<WatchdogSetting> w = iwdg_setting(kWatchdogTimeout.count_us(), kLsiHz);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w.value.pr, 0U);  // divider 4: the finest step that reaches 100 ms
  EXPECT_EQ(w.value.reload, 799U);
  EXPECT_EQ(iwdg_timeout_us(w.value, kLsiHz), 100000);
}

TEST(Stm32f407Watchdog, WithinTheLsiTolerance) {
  // DS8626: the LSI is 17 to 47 kHz, so the nominal 100 ms is really 68 to 188 ms. The
  // firmware services it every 40 ms, so even the fastest LSI leaves a late tick's room.
  const WatchdogSetting w = iwdg_setting(kWatchdogTimeout.count_us(), kLsiHz).value;
  const std::int64_t fastest_us = iwdg_timeout_us(w, kLsiMaxHz);
  const std::int64_t slowest_us = iwdg_timeout_us(w, kLsiMinHz);
  EXPECT_NEAR(static_cast<double>(fastest_us), 68085.0, 1.0);
  EXPECT_NEAR(static_cast<double>(slowest_us), 188235.0, 1.0);
  EXPECT_GT(fastest_us, (kLoadLoopPeriod + kSpeedLoopPeriod).count_us());
}

TEST(Stm32f407Watchdog, EraseStretchOutlastsTheErase) {
  const hal::Result<WatchdogSetting> w = iwdg_setting(kWatchdogEraseTimeout.count_us(), kLsiHz);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(iwdg_timeout_us(w.value, kLsiHz), 2000000);
  EXPECT_GT(iwdg_timeout_us(w.value, kLsiMaxHz), kFlashEraseBudget.count_us());
  EXPECT_FALSE(iwdg_setting(40000000, kLsiHz).ok());  // beyond 256 x 4096 / 32 kHz
  EXPECT_FALSE(iwdg_setting(0, kLsiHz).ok());
}

}  // namespace

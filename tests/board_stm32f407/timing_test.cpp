// Baud rate, loop timer, ADC timing and watchdog arithmetic of the STM32F407 board, on
// literal RM0090 and DS8626 values, and the settings each function refuses.
#include <gtest/gtest.h>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/clock_math.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Usart, Brr115200At42Mhz) {
  const hal::Result<BaudSetting> b = usart_baud(42000000U, 115200U);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.value.brr, 365U);  // USARTDIV 22.8125: mantissa 22, fraction 13
  EXPECT_EQ(b.value.brr >> 4U, 22U);
  EXPECT_EQ(b.value.brr & 0xFU, 13U);
  EXPECT_EQ(b.value.actual_baud, 115068U);
  EXPECT_EQ(b.value.error_ppm, -1145);
}

TEST(Stm32f407Usart, Brr115200OnTheHsiFallback) {
  // After a clock-tree failure APB1 runs at the HSI's 16 MHz (clock_tree.hpp).
  const hal::Result<BaudSetting> b = usart_baud(16000000U, 115200U);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.value.brr, 139U);  // USARTDIV 8.6875
  EXPECT_EQ(b.value.actual_baud, 115108U);
  EXPECT_EQ(b.value.error_ppm, -798);
  EXPECT_EQ(kLinkBaudOnHsi.value.brr, 139U);
}

TEST(Stm32f407Usart, ImpossibleRatesRefused) {
  EXPECT_FALSE(usart_baud(42000000U, 0U).ok());
  EXPECT_FALSE(usart_baud(42000000U, 3000000U).ok());  // divisor below 16
  EXPECT_TRUE(usart_baud(42000000U, 2625000U).ok());   // divisor exactly 16
  EXPECT_FALSE(usart_baud(42000000U, 300U).ok());      // mantissa beyond 12 bits
}

TEST(Stm32f407Timer, PeriodsOnTheApb1TimerClock) {
  // 84 MHz: a 10 kHz tick is PSC 8399; 5 ms is then 50 ticks.
  const hal::Result<TimerSetting> coarse = periodic_timer(84000000U, 10000U, 5000, 16U);
  ASSERT_TRUE(coarse.ok());
  EXPECT_EQ(coarse.value.psc, 8399U);
  EXPECT_EQ(coarse.value.arr, 49U);
  EXPECT_EQ(timer_period_ns(84000000U, coarse.value), 5000000U);
  // 40 ms at 1 MHz still fits a 16-bit counter.
  const hal::Result<TimerSetting> load = periodic_timer(84000000U, 1000000U, 40000, 16U);
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(load.value.arr, 39999U);
  EXPECT_EQ(timer_period_ns(84000000U, {0U, 83U}), 1000U);
}

TEST(Stm32f407Timer, InexactOrTooLongPeriodsRefused) {
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 5000000U, 5000, 32U).ok());  // 84 / 5 not whole
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 3000U, 5001, 32U).ok());     // 15.003 ticks
  EXPECT_TRUE(periodic_timer(kApb1TimerHz, 3000U, 5000, 32U).ok());      // 15 ticks
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 70000, 16U).ok());  // > 2^16 ticks
  EXPECT_TRUE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 65536, 16U).ok());
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, kLoopTimerTickHz, 0, 32U).ok());
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 0U, 5000, 32U).ok());
  EXPECT_FALSE(periodic_timer(kApb1TimerHz, 1000U, 5000, 32U).ok());  // PSC beyond 16 bits
}

TEST(Stm32f407Timer, PrioritiesNestInTheImplementedBits) {
  // The F407 implements the upper four priority bits; lower preempts.
  const std::uint8_t chain[] = {kClockWrapPriority, kLinkPriority, kSpeedLoopPriority,
                                kLoadLoopPriority};
  for (std::size_t i = 0; i < sizeof(chain); ++i) {
    EXPECT_EQ(chain[i] & 0x0FU, 0U) << i;
    if (i > 0U) {
      EXPECT_GT(chain[i], chain[i - 1U]) << i;
    }
  }
}

TEST(Stm32f407Adc, SampleTimeForTheSource) {
  // (10 k + 6 k) x 7 pF x ln(2^14) = 1.087 us; at 21 MHz 15 cycles (0.71 us) are too
  // short and 28 (1.33 us) enough: code 2.
  EXPECT_EQ(adc_settle_ps(10000U), 1086848U);
  const hal::Result<std::uint32_t> code = adc_sample_code(21000000U, 10000U);
  ASSERT_TRUE(code.ok());
  EXPECT_EQ(code.value, 2U);
  EXPECT_EQ(kAdcSampleCycles[code.value], 28U);
  // No source resistance: the switch's 6 k alone settle in 15 cycles.
  EXPECT_EQ(adc_sample_code(21000000U, 0U).value, 1U);
  // Three conversions of 28 + 12 cycles at 21 MHz: 5.7 us.
  EXPECT_EQ(adc_sequence_ns(21000000U, 2U, 3U), 5714U);
  EXPECT_FALSE(adc_sample_code(21000000U, 10000000U).ok());  // 10 MOhm cannot be sampled
}

TEST(Stm32f407Adc, PrescalerKeepsAdcclkUnder36Mhz) {
  EXPECT_EQ(adc_prescaler(84000000U), 4U);   // 21 MHz
  EXPECT_EQ(adc_prescaler(72000000U), 2U);   // 36 MHz, the limit itself
  EXPECT_EQ(adc_prescaler(168000000U), 6U);  // 28 MHz
  EXPECT_EQ(adc_prescaler(300000000U), 0U);  // no divider is enough
}

TEST(Stm32f407Watchdog, HundredMsAtTypicalLsi) {
  const hal::Result<WatchdogSetting> w = iwdg_setting(100000, 32000U);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w.value.pr, 0U);  // divider 4: the finest step that reaches 100 ms
  EXPECT_EQ(w.value.reload, 799U);
}

TEST(Stm32f407Watchdog, WithinTheLsiTolerance) {
  // DS8626: the LSI is 17 to 47 kHz, so the nominal 100 ms is really 68 to 188 ms.
  const WatchdogSetting w{0U, 799U};
  EXPECT_EQ(iwdg_timeout_us(w, 47000U), 68085);
  EXPECT_EQ(iwdg_timeout_us(w, 17000U), 188235);
  EXPECT_EQ(iwdg_timeout_us(w, 32000U), 100000);
}

TEST(Stm32f407Watchdog, EraseStretchAndTheLimits) {
  const hal::Result<WatchdogSetting> w = iwdg_setting(2000000, 32000U);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w.value.pr, 2U);  // divider 16: 4000 counts
  EXPECT_EQ(w.value.reload, 3999U);
  EXPECT_EQ(iwdg_timeout_us(w.value, 47000U), 1361702);  // the fastest LSI: still > 1 s
  // The longest: divider 256, 4096 counts, 32.768 s at 32 kHz.
  const hal::Result<WatchdogSetting> longest = iwdg_setting(32768000, 32000U);
  ASSERT_TRUE(longest.ok());
  EXPECT_EQ(longest.value.pr, 6U);
  EXPECT_EQ(longest.value.reload, 4095U);
  EXPECT_FALSE(iwdg_setting(40000000, 32000U).ok());  // beyond 256 x 4096 / 32 kHz
  EXPECT_FALSE(iwdg_setting(0, 32000U).ok());
  EXPECT_FALSE(iwdg_setting(100000, 0U).ok());
}

}  // namespace

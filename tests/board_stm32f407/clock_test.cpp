// The clock arithmetic behind board.hpp's tree, with RM0090's literal limits and register
// layout: the PLL settings it accepts and refuses, RCC_PLLCFGR's fields, the APB
// prescaler codes, the flash wait states, and the bounded waits' poll counts. (The
// board's own rates are static_asserts in board.hpp.)
#include <gtest/gtest.h>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/clock_math.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Clock, BoardPllIsM4N168P2Q7) {
  // RM0090 6.3.2 recommends a 2 MHz VCO input (less jitter): 8 MHz / 4.
  EXPECT_EQ(kPll.m, 4U);
  EXPECT_EQ(kPll.n, 168U);
  EXPECT_EQ(kPll.p, 2U);
  EXPECT_EQ(kPll.q, 7U);
  const PllClocks k = pll_clocks(8000000U, {4U, 168U, 2U, 7U});
  EXPECT_EQ(k.vco_input_hz, 2000000U);
  EXPECT_EQ(k.vco_hz, 336000000U);
  EXPECT_EQ(k.sysclk_hz, 168000000U);
  EXPECT_EQ(k.usb_hz, 48000000U);
}

TEST(Stm32f407Clock, PllLimitsAreEnforced) {
  // Each refused setting breaks one limit only; its neighbour at the limit is accepted.
  EXPECT_FALSE(pll_valid(8000000U, {4U, 217U, 4U, 10U}));  // VCO 434 MHz, above 432
  EXPECT_TRUE(pll_valid(8000000U, {4U, 216U, 4U, 9U}));    // VCO 432 MHz
  EXPECT_FALSE(pll_valid(8000000U, {8U, 99U, 2U, 3U}));    // VCO 99 MHz, below 100
  EXPECT_TRUE(pll_valid(8000000U, {8U, 100U, 2U, 3U}));    // VCO 100 MHz
  EXPECT_FALSE(pll_valid(8000000U, {2U, 84U, 2U, 7U}));    // VCO input 4 MHz
  EXPECT_FALSE(pll_valid(8000000U, {16U, 336U, 2U, 7U}));  // VCO input 0.5 MHz
  EXPECT_FALSE(pll_valid(8000000U, {4U, 180U, 2U, 8U}));   // SYSCLK 180 MHz
  EXPECT_FALSE(pll_valid(8000000U, {4U, 168U, 3U, 7U}));   // P must be even
  EXPECT_FALSE(pll_valid(8000000U, {4U, 168U, 2U, 6U}));   // USB 56 MHz
  EXPECT_FALSE(pll_valid(5000000U, {3U, 200U, 2U, 7U}));   // 5 MHz / 3 is not whole
  EXPECT_TRUE(pll_valid(6000000U, {3U, 168U, 2U, 7U}));    // 6 MHz / 3 is
  EXPECT_FALSE(pll_valid(8000000U, {1U, 168U, 2U, 7U}));   // M below 2
  EXPECT_FALSE(pll_valid(8000000U, {4U, 168U, 2U, 16U}));  // Q beyond 15
  EXPECT_TRUE(pll_valid(16000000U, {8U, 168U, 2U, 7U}));   // the same tree on the HSI
}

TEST(Stm32f407Clock, PllcfgrFieldsInPlace) {
  // From the reset value (RM0090 6.3.2): PLLM [5:0] = 4, PLLN [14:6] = 168, PLLP [17:16]
  // = 0 (/2), PLLSRC [22] = 1 (HSE), PLLQ [27:24] = 7, reserved bits as they were.
  EXPECT_EQ(pllcfgr_value(0x24003010U, {4U, 168U, 2U, 7U}, true), 0x27402A04U);
  // Every reserved bit kept, PLLSRC cleared for the HSI.
  EXPECT_EQ(pllcfgr_value(0xFFFFFFFFU, {4U, 168U, 2U, 7U}, false), 0xF7BCAA04U);
  // P = 4 is code 01.
  EXPECT_EQ(pllcfgr_value(0U, {8U, 336U, 4U, 7U}, true), 0x07415408U);
}

TEST(Stm32f407Clock, PrescalerCodesAndWaitStates) {
  EXPECT_EQ(apb_prescaler_code(1U), 0U);
  EXPECT_EQ(apb_prescaler_code(2U), 4U);  // PPRE = 100
  EXPECT_EQ(apb_prescaler_code(4U), 5U);  // 101
  EXPECT_EQ(apb_prescaler_code(8U), 6U);
  EXPECT_EQ(apb_prescaler_code(16U), 7U);
  EXPECT_EQ(timer_clock_hz(42000000U, 4U), 84000000U);  // a divided bus: timers at x2
  EXPECT_EQ(timer_clock_hz(16000000U, 1U), 16000000U);
  // RM0090 table 10, 2.7-3.6 V: 30 MHz per wait state.
  EXPECT_EQ(flash_wait_states(168000000U), 5U);
  EXPECT_EQ(flash_wait_states(150000000U), 4U);
  EXPECT_EQ(flash_wait_states(30000000U), 0U);
  EXPECT_EQ(flash_wait_states(30000001U), 1U);
  EXPECT_EQ(flash_wait_states(16000000U), 0U);
}

TEST(Stm32f407Clock, PollCounts) {
  // Four cycles a poll at least: 100 ms at 16 MHz is 400 000 polls, 1 ms at 168 MHz
  // 42 000, and a budget shorter than one poll none (wait_for still checks once).
  EXPECT_EQ(polls_for(100000U, 16000000U), 400000U);
  EXPECT_EQ(polls_for(1000U, 168000000U), 42000U);
  EXPECT_EQ(polls_for(1U, 1000000U), 0U);
  // The longest wait the board bounds by polls, the 1 s erase at 168 MHz, in 32 bits.
  EXPECT_EQ(polls_for(1000000U, 168000000U), 42000000U);
}

}  // namespace

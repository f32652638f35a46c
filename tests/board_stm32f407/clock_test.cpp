// The clock tree of board.hpp: the PLL on the 8 MHz crystal gives 168 MHz and the
// 48 MHz USB clock within RM0090's limits, the register value carries each field where
// RM0090 puts it, and the buses and flash wait states follow.
#include <gtest/gtest.h>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/clock_math.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Clock, PllGives168MhzAnd48MhzUsb) {
  const PllClocks k = pll_clocks(kHseHz, kPll);
  EXPECT_EQ(k.vco_input_hz, 1000000U);
  EXPECT_EQ(k.vco_hz, 336000000U);
  EXPECT_EQ(k.sysclk_hz, 168000000U);
  EXPECT_EQ(k.usb_hz, 48000000U);
  EXPECT_TRUE(pll_valid(kHseHz, kPll));
}

TEST(Stm32f407Clock, VcoWithin100To432Mhz) {
  const PllClocks k = pll_clocks(kHseHz, kPll);
  EXPECT_GE(k.vco_hz, 100000000U);
  EXPECT_LE(k.vco_hz, 432000000U);
  EXPECT_GE(k.vco_input_hz, 1000000U);
  EXPECT_LE(k.vco_input_hz, 2000000U);
}

TEST(Stm32f407Clock, PllLimitsAreEnforced) {
  EXPECT_FALSE(pll_valid(kHseHz, {8U, 440U, 2U, 7U}));  // VCO 440 MHz, N above 432
  EXPECT_FALSE(pll_valid(kHseHz, {8U, 90U, 2U, 7U}));   // VCO 90 MHz, below 100
  EXPECT_FALSE(pll_valid(kHseHz, {2U, 84U, 2U, 7U}));   // VCO input 4 MHz
  EXPECT_FALSE(pll_valid(kHseHz, {8U, 360U, 2U, 7U}));  // SYSCLK 180 MHz
  EXPECT_FALSE(pll_valid(kHseHz, {8U, 336U, 3U, 7U}));  // P must be even
  EXPECT_FALSE(pll_valid(kHseHz, {8U, 336U, 2U, 6U}));  // USB 56 MHz
  EXPECT_TRUE(pll_valid(kHsiHz, {16U, 336U, 2U, 7U}));  // the same tree on the HSI
}

TEST(Stm32f407Clock, PllcfgrFieldsInPlace) {
  constexpr std::uint32_t kReset = 0x24003010U;  // RM0090 6.3.2 reset value
  const std::uint32_t v = pllcfgr_value(kReset, kPll, true);
  EXPECT_EQ(v & 0x3FU, 8U);                          // PLLM
  EXPECT_EQ((v >> 6U) & 0x1FFU, 336U);               // PLLN
  EXPECT_EQ((v >> 16U) & 0x3U, 0U);                  // PLLP = 2
  EXPECT_EQ((v >> 22U) & 0x1U, 1U);                  // PLLSRC = HSE
  EXPECT_EQ((v >> 24U) & 0xFU, 7U);                  // PLLQ
  EXPECT_EQ(v & 0xF0000000U, kReset & 0xF0000000U);  // reserved bits kept
  EXPECT_EQ(v, 0x27405408U);
}

TEST(Stm32f407Clock, BusesAndWaitStates) {
  EXPECT_EQ(kAhbHz, 168000000U);
  EXPECT_EQ(kApb1Hz, 42000000U);
  EXPECT_EQ(kApb2Hz, 84000000U);
  EXPECT_EQ(kApb1TimerHz, 84000000U);
  EXPECT_EQ(apb_prescaler_code(4U), 5U);  // PPRE1 = 101
  EXPECT_EQ(apb_prescaler_code(2U), 4U);  // PPRE2 = 100
  EXPECT_EQ(flash_wait_states(168000000U), 5U);
  EXPECT_EQ(flash_wait_states(30000000U), 0U);
  EXPECT_EQ(flash_wait_states(30000001U), 1U);
  EXPECT_EQ(flash_wait_states(16000000U), 0U);
}

TEST(Stm32f407Clock, BoundedWaitsLastAtLeastTheirBudget) {
  // A poll is at least kMinCyclesPerPoll cycles, so the count covers the budget.
  const std::uint32_t polls = polls_for(kHseStartupBudgetUs, kHsiHz);
  EXPECT_GE(static_cast<std::uint64_t>(polls) * kMinCyclesPerPoll,
            static_cast<std::uint64_t>(kHseStartupBudgetUs) * (kHsiHz / 1000000U));
  EXPECT_GT(polls, 0U);
}

}  // namespace

// The boot line's decoding of RCC_CSR (which flag wins when one reset sets several) and
// its text.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "board/stm32f407/boot_report.hpp"
#include "board/stm32f407/clock_tree.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

// RCC_CSR's reset flags (RM0090 7.3.21), as literals.
constexpr std::uint32_t kBor = 1U << 25U;
constexpr std::uint32_t kPin = 1U << 26U;
constexpr std::uint32_t kPor = 1U << 27U;
constexpr std::uint32_t kSft = 1U << 28U;
constexpr std::uint32_t kIwdg = 1U << 29U;
constexpr std::uint32_t kWwdg = 1U << 30U;
constexpr std::uint32_t kLpwr = 1U << 31U;
constexpr std::uint32_t kLsiOn = 1U << 0U;  // LSION and LSIRDY are not reset flags
constexpr std::uint32_t kLsiRdy = 1U << 1U;

TEST(Stm32f407BootReport, WhatEachResetLeaves) {
  EXPECT_EQ(reset_cause(0x0E000000U), ResetCause::power_on);  // the reset value: POR, PIN, BOR
  EXPECT_EQ(reset_cause(kIwdg | kPin), ResetCause::watchdog);
  EXPECT_EQ(reset_cause(kWwdg | kPin), ResetCause::window_watchdog);
  EXPECT_EQ(reset_cause(kSft | kPin), ResetCause::software);
  EXPECT_EQ(reset_cause(kLpwr | kPin), ResetCause::low_power);
  EXPECT_EQ(reset_cause(kBor | kPin), ResetCause::brown_out);
  EXPECT_EQ(reset_cause(kPin), ResetCause::pin);
  EXPECT_EQ(reset_cause(0U), ResetCause::unknown);
  EXPECT_EQ(reset_cause(kLsiOn | kLsiRdy), ResetCause::unknown);
}

TEST(Stm32f407BootReport, PriorityWhenFlagsBuildUp) {
  // A watchdog reset before the flags were cleared after power-on: the watchdog's.
  EXPECT_EQ(reset_cause(kIwdg | kPor | kBor | kPin), ResetCause::watchdog);
  EXPECT_EQ(reset_cause(kIwdg | kWwdg), ResetCause::watchdog);
  EXPECT_EQ(reset_cause(kWwdg | kLpwr | kSft), ResetCause::window_watchdog);
  EXPECT_EQ(reset_cause(kLpwr | kSft), ResetCause::low_power);
  EXPECT_EQ(reset_cause(kSft | kPor), ResetCause::software);
  EXPECT_EQ(reset_cause(kPor | kBor), ResetCause::power_on);
  EXPECT_EQ(reset_cause(kBor | kPin), ResetCause::brown_out);
}

TEST(Stm32f407BootReport, RamLostOnPowerOnAndBrownOut) {
  EXPECT_TRUE(ram_lost(0x0E000000U));
  EXPECT_TRUE(ram_lost(kBor | kPin));
  EXPECT_TRUE(ram_lost(kIwdg | kPor));
  EXPECT_FALSE(ram_lost(kIwdg | kPin));
  EXPECT_FALSE(ram_lost(kSft | kPin));
  EXPECT_FALSE(ram_lost(kPin));
}

TEST(Stm32f407BootReport, Names) {
  EXPECT_STREQ(reset_cause_name(ResetCause::watchdog), "watchdog");
  EXPECT_STREQ(reset_cause_name(ResetCause::power_on), "power_on");
  EXPECT_STREQ(reset_cause_name(ResetCause::unknown), "unknown");
  EXPECT_STREQ(reset_cause_name(static_cast<ResetCause>(200)), "unknown");
  EXPECT_STREQ(clock_fault_name(ClockFault::none), "ok");
  EXPECT_STREQ(clock_fault_name(ClockFault::pll_config), "pll_config");
  EXPECT_STREQ(clock_fault_name(ClockFault::hsi_not_restored), "hsi_not_restored");
  EXPECT_STREQ(clock_fault_name(static_cast<ClockFault>(200)), "unknown");
}

std::string text(const BootLine& line) {
  return {static_cast<const char*>(line.text), line.length};
}

TEST(Stm32f407BootReport, Line) {
  EXPECT_EQ(text(boot_line({ResetCause::watchdog, ClockFault::none, 0U, 0U})),
            "BOOT saw-stm32f407 reset=watchdog clock=ok exception=0 rx_errors=0\n");
  // A HardFault (exception 3) reset by the runtime, on a board whose crystal is dead.
  EXPECT_EQ(text(boot_line({ResetCause::software, ClockFault::hse_not_ready, 3U, 17U})),
            "BOOT saw-stm32f407 reset=software clock=hse_not_ready exception=3 rx_errors=17\n");
}

TEST(Stm32f407BootReport, LongestLineFits) {
  const BootLine line = boot_line(
      {ResetCause::window_watchdog, ClockFault::hsi_not_restored, 4294967295U, 4294967295U});
  EXPECT_EQ(text(line),
            "BOOT saw-stm32f407 reset=window_watchdog clock=hsi_not_restored "
            "exception=4294967295 rx_errors=4294967295\n");
  EXPECT_LT(line.length, kBootLineCapacity);
}

}  // namespace

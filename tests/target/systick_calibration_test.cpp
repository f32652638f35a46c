// The loop costs in docs/performance.md are SysTick counts turned into instructions:
// under -icount shift=N each instruction is 2^N ns of virtual time and SysTick counts
// the 25 MHz clock. This checks that conversion on a loop of known length.
#include <gtest/gtest.h>

#include <cstdint>

#include "board/cortex_m/core.hpp"

namespace {

// Two instructions per iteration (subs, bne), plus the setup: exactly known.
std::uint32_t counts_for_loop(std::uint32_t iterations) {
  board::cortex_m::systick_start_free_running();
  const std::uint32_t before = board::cortex_m::systick_now();
  asm volatile(
      "1: subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(iterations)
      :
      : "cc");
  return board::cortex_m::systick_elapsed(before, board::cortex_m::systick_now());
}

TEST(SysTickCalibration, CountsTwoToTheShiftOverFortyPerInstruction) {
  constexpr std::uint32_t kIterations = 100000;
  const double counts_per_instruction =
      static_cast<double>(1U << SAW_TARGET_ICOUNT_SHIFT) / 40.0;  // 40 ns per 25 MHz count
  const double expected = 2.0 * kIterations * counts_per_instruction;
  const double measured = counts_for_loop(kIterations);
  EXPECT_NEAR(measured, expected, 0.001 * expected) << "SysTick counts for 200 000 instructions";
  // Twice the loop, twice the count: the conversion is linear, not an offset.
  const double doubled = counts_for_loop(2 * kIterations);
  EXPECT_NEAR(doubled / measured, 2.0, 0.001);
}

}  // namespace

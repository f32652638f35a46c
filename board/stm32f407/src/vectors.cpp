// The STM32F407 vector table: the Cortex-M4's 16 system exceptions and the chip's 82
// interrupts (RM0090 table 61). It sits alone in flash sector 0 (stm32f407.ld), where the
// chip boots from. The image defines the handlers it uses; every other vector records
// an unexpected exception and resets (board/cortex_m/startup.cpp).
#include "board/cortex_m/startup.hpp"
#include "board/stm32f407/board.hpp"

using board::cortex_m::Vector;

extern "C" {
// Weak: an image that does not define one gets the unexpected-exception path.
[[gnu::weak]] void stm32_tim2() {
  unexpected_exception();
}
[[gnu::weak]] void stm32_usart2() {
  unexpected_exception();
}
[[gnu::weak]] void stm32_tim5() {
  unexpected_exception();
}
[[gnu::weak]] void stm32_tim7() {
  unexpected_exception();
}
}

namespace {

constexpr unsigned kSystemVectors = 15U;  // exceptions 1..15, after the initial stack
// Exceptions 7..10 and 13 are reserved and must read 0.
constexpr bool reserved(unsigned exception) {
  return (exception >= 7U && exception <= 10U) || exception == 13U;
}

struct VectorTable {
  void* initial_stack;
  Vector system[kSystemVectors];
  Vector irq[board::stm32f407::kIrqCount];
};

constexpr VectorTable make_table() {
  VectorTable t{&__stack_top, {}, {}};
  for (unsigned e = 1U; e <= kSystemVectors; ++e) {
    t.system[e - 1U] = reserved(e) ? nullptr : unexpected_exception;
  }
  for (Vector& v : t.irq) {
    v = unexpected_exception;
  }
  t.system[0] = reset_handler;  // exception 1
  t.irq[board::stm32f407::kTim2Irq] = stm32_tim2;
  t.irq[board::stm32f407::kUsart2Irq] = stm32_usart2;
  t.irq[board::stm32f407::kTim5Irq] = stm32_tim5;
  t.irq[board::stm32f407::kTim7Irq] = stm32_tim7;
  return t;
}

}  // namespace

// NOLINTNEXTLINE(cppcoreguidelines-avoid-non-const-global-variables): read by the core only
[[gnu::section(".vectors"), gnu::used]] const VectorTable vector_table = make_table();
static_assert(sizeof(VectorTable) == 4U * (16U + board::stm32f407::kIrqCount));

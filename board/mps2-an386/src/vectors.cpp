// The mps2-an386 vector table: the Cortex-M4's 16 system exceptions and the board's 32
// interrupts. An image defines the handlers it uses; every other vector records an
// unexpected exception and resets (board/cortex_m/startup.cpp).
#include "board/mps2/vectors.hpp"
#include "board/cortex_m/startup.hpp"
#include "board/mps2/board.hpp"

using board::cortex_m::Vector;

extern "C" {
// Weak: an image that does not define one gets the unexpected-exception path.
[[gnu::weak]] void mps2_nmi() {
  unexpected_exception();
}
[[gnu::weak]] void mps2_uart0_rx() {
  unexpected_exception();
}
[[gnu::weak]] void mps2_uart1_rx() {
  unexpected_exception();
}
[[gnu::weak]] void mps2_timer0() {
  unexpected_exception();
}
[[gnu::weak]] void mps2_timer1() {
  unexpected_exception();
}
}

namespace {
struct VectorTable {
  void* initial_stack;
  Vector system[15];
  Vector irq[board::mps2::kIrqCount];
};

constexpr VectorTable make_table() {
  VectorTable t{&__stack_top, {}, {}};
  for (Vector& v : t.system) {
    v = unexpected_exception;
  }
  for (Vector& v : t.irq) {
    v = unexpected_exception;
  }
  t.system[0] = reset_handler;  // exception 1
  t.system[1] = mps2_nmi;       // exception 2: the watchdog's first expiry
  t.irq[board::mps2::kUart0RxIrq] = mps2_uart0_rx;
  t.irq[board::mps2::kUart1RxIrq] = mps2_uart1_rx;
  t.irq[board::mps2::kTimer0Irq] = mps2_timer0;
  t.irq[board::mps2::kTimer1Irq] = mps2_timer1;
  return t;
}
}  // namespace

// NOLINTNEXTLINE(cppcoreguidelines-avoid-non-const-global-variables): read by the core only
[[gnu::section(".vectors"), gnu::used]] const VectorTable vector_table = make_table();

#include "board/cortex_m/core.hpp"

namespace board::cortex_m {

void enable_fpu() {
  set_bits32(kScbCpacr, 0xFU << 20U);
  asm volatile("dsb\n\tisb" ::: "memory");
}

void nvic_enable(unsigned irq) {
  write32(kNvicIser + 4U * (irq / 32U), 1U << (irq % 32U));
}
void nvic_disable(unsigned irq) {
  write32(kNvicIcer + 4U * (irq / 32U), 1U << (irq % 32U));
}
void nvic_set_pending(unsigned irq) {
  write32(kNvicIspr + 4U * (irq / 32U), 1U << (irq % 32U));
}

void nvic_set_priority(unsigned irq, std::uint8_t priority) {
  const Address word = kNvicIpr + 4U * (irq / 4U);
  const unsigned shift = 8U * (irq % 4U);
  write32(word, with_field(read32(word), shift, 8U, priority));
}

void systick_start_free_running() {
  write32(kSysTickCsr, 0U);
  write32(kSysTickRvr, kSysTickMask);
  write32(kSysTickCvr, 0U);
  write32(kSysTickCsr, kSysTickEnable | kSysTickProcessorClock);
}

void system_reset() {
  asm volatile("dsb" ::: "memory");
  write32(kScbAircr, kAircrSysResetReq);
  asm volatile("dsb" ::: "memory");
  for (;;) {
  }
}

}  // namespace board::cortex_m

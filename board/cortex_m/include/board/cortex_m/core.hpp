// The Cortex-M4 core peripherals every board shares: NVIC, SysTick, SCB and the FPU
// enable. Addresses and bits from the ARMv7-M Architecture Reference Manual.
#pragma once

#include <cstdint>

#include "board/cortex_m/mmio.hpp"

namespace board::cortex_m {

inline constexpr Address kSysTickCsr = 0xE000E010;  // control and status
inline constexpr Address kSysTickRvr = 0xE000E014;  // reload value (24 bits)
inline constexpr Address kSysTickCvr = 0xE000E018;  // current value, counts down
inline constexpr std::uint32_t kSysTickEnable = 1U << 0U;
inline constexpr std::uint32_t kSysTickProcessorClock = 1U << 2U;
inline constexpr std::uint32_t kSysTickMask = 0x00FFFFFFU;

inline constexpr Address kNvicIser = 0xE000E100;  // set-enable, one bit per IRQ
inline constexpr Address kNvicIcer = 0xE000E180;  // clear-enable
inline constexpr Address kNvicIspr = 0xE000E200;  // set-pending
inline constexpr Address kNvicIpr = 0xE000E400;   // priority bytes
inline constexpr Address kScbVtor = 0xE000ED08;
inline constexpr Address kScbAircr = 0xE000ED0C;
inline constexpr Address kScbCpacr = 0xE000ED88;
inline constexpr std::uint32_t kAircrSysResetReq = 0x05FA0004U;  // VECTKEY | SYSRESETREQ

// Full access for CP10 and CP11: must precede the first floating-point instruction.
void enable_fpu();

void nvic_enable(unsigned irq);
void nvic_disable(unsigned irq);
void nvic_set_pending(unsigned irq);
// `priority` in the implemented top bits (the M4 has at least 3): lower preempts.
void nvic_set_priority(unsigned irq, std::uint8_t priority);

// Free-running 24-bit SysTick on the processor clock. Under QEMU with -icount it
// advances in proportion to executed instructions, which is how the loops are costed.
void systick_start_free_running();
inline std::uint32_t systick_now() {
  return read32(kSysTickCvr);
}
// Counts elapsed between two readings of the down-counter (one wrap at most).
constexpr std::uint32_t systick_elapsed(std::uint32_t earlier, std::uint32_t later) {
  return (earlier - later) & kSysTickMask;
}

[[noreturn]] void system_reset();

inline void disable_interrupts() {
  asm volatile("cpsid i" ::: "memory");
}
inline void enable_interrupts() {
  asm volatile("cpsie i" ::: "memory");
}

}  // namespace board::cortex_m

// What the production board says about its start, in one line on the operator link
// before the firmware starts (docs/targets.md):
//   BOOT saw-stm32f407 reset=<cause> clock=<fault> exception=<n> rx_errors=<n>
// the RCC_CSR reset flags decoded to one cause, the clock tree's fault (ok if none), the
// exception the shared runtime recorded before the reset (0 if none), and the bytes the
// link lost or dropped in the run before (0 after a power-on). No register access, so
// the host tests check the decoding and the text.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/clock_tree.hpp"

namespace board::stm32f407 {

enum class ResetCause : std::uint8_t {
  unknown,   // no flag set: a reset the flags do not record, or RMVF already ran
  watchdog,  // IWDG
  window_watchdog,
  low_power,
  software,  // SYSRESETREQ: also after an unexpected exception (see exception=)
  power_on,
  brown_out,
  pin,  // NRST alone
};

// RCC_CSR's flags (RM0090 7.3.21) build up until RMVF clears them, and one reset sets
// several: every internal reset also drives NRST (PINRSTF), a power-on sets BORRSTF and
// PINRSTF as well. So the flag that only its own source sets wins: the watchdogs, the
// low-power and the software reset first, then power-on, brown-out, and the pin last.
ResetCause reset_cause(std::uint32_t csr);
const char* reset_cause_name(ResetCause cause);
const char* clock_fault_name(ClockFault fault);
// Power-on and brown-out leave the SRAM undefined, .noinit included.
bool ram_lost(std::uint32_t csr);

struct BootReport {
  ResetCause reset;
  ClockFault clock;
  std::uint32_t exception;
  std::uint32_t receive_errors;
};

inline constexpr std::size_t kBootLineCapacity = 112U;  // the longest line fits, LF included
struct BootLine {
  char text[kBootLineCapacity];
  std::size_t length;  // of the text, which ends in LF; not terminated
};
BootLine boot_line(const BootReport& report);

}  // namespace board::stm32f407

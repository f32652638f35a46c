// The clock tree: from the 16 MHz HSI the chip resets on to the 168 MHz PLL on the 8 MHz
// crystal (board.hpp), with the flash wait states and bus prescalers set before the
// switch so nothing ever runs beyond its limit.
#pragma once

#include <cstdint>

#include "hal/status.hpp"

namespace board::stm32f407 {

enum class ClockFault : std::uint8_t {
  none,
  hse_not_ready,     // the crystal did not start (HSERDY)
  flash_latency,     // the wait states did not take (FLASH_ACR read back)
  pll_config,        // the PLL would not stop for its set-up, or PLLCFGR read back wrong
  pll_not_locked,    // PLLRDY
  switch_failed,     // SWS never showed the PLL
  hsi_not_restored,  // after any of these, SWS never showed the HSI either: clock unknown
};

struct ClockTreeResult {
  hal::Status status;
  ClockFault fault;
};

// Each ready flag is waited for a bounded time. On any failure the chip is put back on
// the HSI with every bus at /1 (16 MHz) and the PLL and the HSE off, and the fault is
// returned: every rate in board.hpp assumes 168 MHz, so the caller must not start the
// loops then (the link only at kLinkBaudOnHsi). If the HSI does not come back either,
// the fault is hsi_not_restored and the clocks are left as they are: no rate is known.
ClockTreeResult start_clock_tree();

}  // namespace board::stm32f407

// Bounded waits on a register flag: every wait for the hardware has an end, and the
// caller says what to do when it comes.
#pragma once

#include <cstdint>

#include "board/cortex_m/mmio.hpp"

namespace board::stm32f407 {

// Polls until (register & mask) == expected, at most `polls` times (see polls_for in
// clock_math.hpp for how many polls last how long). True if the condition was met.
inline bool wait_for(cortex_m::Address address, std::uint32_t mask, std::uint32_t expected,
                     std::uint32_t polls) {
  for (std::uint32_t i = 0U; i < polls; ++i) {
    if ((cortex_m::read32(address) & mask) == expected) {
      return true;
    }
  }
  return (cortex_m::read32(address) & mask) == expected;
}

}  // namespace board::stm32f407

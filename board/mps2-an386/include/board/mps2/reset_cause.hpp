// Why the board last reset. The chip has no reset-cause register, so the handlers that
// lead to a reset (the watchdog's NMI, an unexpected exception, a PIL link error) write
// it into .noinit RAM first, and the next boot reads and clears it.
#pragma once

#include <cstdint>

#include "board/mps2/pil_frame.hpp"

namespace board::mps2 {

// Read once at boot: the cause recorded before the reset, or power_on.
pil::ResetCause take_reset_cause();
void record_reset_cause(pil::ResetCause cause);
const char* name(pil::ResetCause cause);

}  // namespace board::mps2

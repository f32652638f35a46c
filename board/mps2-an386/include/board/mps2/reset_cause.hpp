// Why the board last reset. The chip has no reset-cause register, so the watchdog's NMI
// writes it into .noinit RAM before it resets, and the next boot reads and clears it. An
// unexpected exception keeps its own record (board/cortex_m/startup.cpp), which
// take_reset_cause() also reads.
#pragma once

#include <cstdint>

#include "board/mps2/pil_frame.hpp"

namespace board::mps2 {

// Read once at boot: the cause recorded before the reset, or power_on. `exception` gets
// the number of the unexpected exception that reset the board (0 if none).
pil::ResetCause take_reset_cause(std::uint32_t& exception);
void record_reset_cause(pil::ResetCause cause);
const char* name(pil::ResetCause cause);

}  // namespace board::mps2

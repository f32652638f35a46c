// ARM semihosting, for test images under QEMU (-semihosting-config enable=on): text to
// the host's console and an exit code that becomes QEMU's exit status. A production
// image never calls it: without a debugger attached the BKPT would fault.
#pragma once

#include <cstddef>

namespace board::cortex_m::semihosting {

// A NUL-terminated text to the host's console (SYS_WRITE0: needs no open handle).
void write(const char* text);
[[noreturn]] void exit(int code);

}  // namespace board::cortex_m::semihosting

// ARM semihosting, for test images under QEMU (-semihosting-config enable=on): text to
// the host's console and an exit code that becomes QEMU's exit status. A production
// image never calls it: without a debugger attached the BKPT would fault.
#pragma once

#include <cstddef>

namespace board::cortex_m::semihosting {

void write(const char* text);
void write(const char* text, std::size_t length);
[[noreturn]] void exit(int code);

}  // namespace board::cortex_m::semihosting

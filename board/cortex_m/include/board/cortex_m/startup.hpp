// The reset path shared by the Cortex-M images: FPU on, .data copied, .bss zeroed,
// constructors run, then main(). Each board supplies its vector table (its IRQ count
// differs) and points the reset vector at reset_handler.
#pragma once

#include <cstdint>

extern "C" {
[[noreturn]] void reset_handler();
// Every vector a board leaves unassigned: records which exception it was and resets.
[[noreturn]] void unexpected_exception();
// Each image's entry point, called by reset_handler (C++ may not call main itself).
int saw_main();
// What happens when saw_main() returns: a firmware image never returns; a test image
// defines this to end the QEMU run with main's result.
[[noreturn]] void saw_after_main(int result);
// The linker script's symbols.
extern std::uint32_t
    __stack_top;  // NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp)
}

namespace board::cortex_m {
using Vector = void (*)();
// The exception number of the last unexpected exception, kept across a reset in
// .noinit (0 if none), so the next boot can report it.
std::uint32_t last_unexpected_exception();
}  // namespace board::cortex_m

#include "board/cortex_m/startup.hpp"

#include <cstddef>
#include <cstdint>

#include "board/cortex_m/core.hpp"

// NOLINTBEGIN(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): the names are
// the linker script's.
extern "C" {
// Arrays, so that walking from start to end stays within one object.
extern std::uint32_t __data_load[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
using Constructor = void (*)();
extern Constructor __init_array_start[];
extern Constructor __init_array_end[];
}
// NOLINTEND(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp)

namespace {
constexpr std::uint32_t kUnexpectedMagic = 0x55E0F00DU;
struct UnexpectedRecord {
  std::uint32_t magic;
  std::uint32_t exception;
};
[[gnu::section(".noinit")]] UnexpectedRecord unexpected_record;  // NOLINT: survives reset
}  // namespace

namespace board::cortex_m {
std::uint32_t last_unexpected_exception() {
  const std::uint32_t e =
      unexpected_record.magic == kUnexpectedMagic ? unexpected_record.exception : 0U;
  unexpected_record.magic = 0U;
  return e;
}
}  // namespace board::cortex_m

extern "C" void reset_handler() {
  // Before anything the compiler might turn into a floating-point instruction.
  board::cortex_m::enable_fpu();
  // Word loops over the linker's symbols (GCC may make them memcpy and memset calls;
  // neither touches .data or .bss).
  // NOLINTBEGIN(cppcoreguidelines-pro-bounds-pointer-arithmetic)
  const std::uint32_t* from = __data_load;
  // Each start and end pair bounds one section of the linker's (comparePointers cannot
  // know that).
  // cppcheck-suppress comparePointers
  for (std::uint32_t* to = __data_start; to < __data_end; ++to, ++from) {
    *to = *from;
  }
  // cppcheck-suppress comparePointers
  for (std::uint32_t* to = __bss_start; to < __bss_end; ++to) {
    *to = 0U;
  }
  // cppcheck-suppress comparePointers
  for (Constructor* c = __init_array_start; c < __init_array_end; ++c) {
    (*c)();
  }
  // NOLINTEND(cppcoreguidelines-pro-bounds-pointer-arithmetic)
  saw_after_main(saw_main());
}

extern "C" void unexpected_exception() {
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  unexpected_record = {kUnexpectedMagic, ipsr & 0x1FFU};
  board::cortex_m::system_reset();
}

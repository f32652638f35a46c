// Memory-mapped register access for the Cortex-M boards. A register is named by its
// address as a constant, so a board's register map is a list of constexpr numbers the
// host tests can check, and every access is one volatile load or store.
#pragma once

#include <cstdint>

namespace board::cortex_m {

using Address = std::uintptr_t;

inline volatile std::uint32_t& reg32(Address address) {
  // The one place an integer becomes a pointer: the register map is fixed by the chip.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast,performance-no-int-to-ptr)
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

inline std::uint32_t read32(Address address) {
  return reg32(address);
}
inline void write32(Address address, std::uint32_t value) {
  reg32(address) = value;
}
inline void set_bits32(Address address, std::uint32_t bits) {
  reg32(address) = reg32(address) | bits;
}
inline void clear_bits32(Address address, std::uint32_t bits) {
  reg32(address) = reg32(address) & ~bits;
}

// A field of `width` bits at `shift`, replaced in a register value.
constexpr std::uint32_t with_field(std::uint32_t value, unsigned shift, unsigned width,
                                   std::uint32_t field) {
  const std::uint32_t mask = ((width >= 32U) ? 0xFFFFFFFFU : ((1U << width) - 1U)) << shift;
  return (value & ~mask) | ((field << shift) & mask);
}

}  // namespace board::cortex_m

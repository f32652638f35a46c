// CRC-32 (IEEE 802.3, reflected, as zlib and Ethernet), for the parameter records.
#pragma once

#include <cstddef>
#include <cstdint>

namespace firmware {

namespace detail {
constexpr std::uint32_t crc32_table_entry(std::uint32_t index) {
  std::uint32_t c = index;
  for (int k = 0; k < 8; ++k) {
    c = (c & 1U) != 0U ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
  }
  return c;
}

struct Crc32Table {
  std::uint32_t entries[256];
};

constexpr Crc32Table make_crc32_table() {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    t.entries[i] = crc32_table_entry(i);
  }
  return t;
}

inline constexpr Crc32Table kCrc32Table = make_crc32_table();
}  // namespace detail

// Continues a CRC: pass the previous result as `crc` (0 to start).
constexpr std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc = detail::kCrc32Table.entries[(crc ^ data[i]) & 0xFFU] ^ (crc >> 8U);
  }
  return ~crc;
}

}  // namespace firmware

#include "board/mps2/ram_flash.hpp"

namespace board::mps2 {
namespace {
constexpr std::uint32_t kFormattedMarker = 0xF1A5C0DEU;
constexpr std::size_t kTotalBytes = kParameterSectors * kParameterSectorBytes;
bool fits(std::size_t address, std::size_t size) {
  return address <= kTotalBytes && size <= kTotalBytes - address;
}
}  // namespace

RamFlashStore::RamFlashStore(RamFlashCells& cells) : cells_(cells) {
  if (cells_.marker != kFormattedMarker) {
    for (std::uint8_t& b : cells_.bytes) {
      b = 0xFFU;
    }
    cells_.marker = kFormattedMarker;
  }
}

hal::Status RamFlashStore::do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) {
  if (!fits(address, size)) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < size; ++i) {
    buffer[i] = cells_.bytes[address + i];
  }
  return hal::Status::ok;
}

hal::Status RamFlashStore::do_program(std::size_t address, const std::uint8_t* data,
                                      std::size_t size) {
  if (!fits(address, size)) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < size; ++i) {
    cells_.bytes[address + i] &= data[i];  // a program can only clear bits
  }
  return hal::Status::ok;
}

hal::Status RamFlashStore::do_erase_sector(std::size_t sector) {
  if (sector >= kParameterSectors) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < kParameterSectorBytes; ++i) {
    cells_.bytes[sector * kParameterSectorBytes + i] = 0xFFU;
  }
  return hal::Status::ok;
}

}  // namespace board::mps2

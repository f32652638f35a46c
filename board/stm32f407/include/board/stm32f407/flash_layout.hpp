// The STM32F407's 1 MiB flash as sectors (RM0090 table 5: four of 16 KiB, one of 64 KiB,
// seven of 128 KiB, single bank), and the parameter store's window onto two of them.
// The store speaks in addresses from 0 (HAL ParameterStore); this maps them to device
// addresses and sector numbers and refuses anything outside the window. Pure constexpr,
// no register access, so the host tests check the same mapping the driver uses.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/status.hpp"

namespace board::stm32f407 {

inline constexpr std::uint32_t kFlashBase = 0x08000000U;
inline constexpr std::uint32_t kFlashBytes = 1024U * 1024U;
inline constexpr unsigned kFlashSectorCount = 12U;

constexpr std::uint32_t flash_sector_bytes(unsigned sector) {
  if (sector < 4U) {
    return 16U * 1024U;
  }
  if (sector == 4U) {
    return 64U * 1024U;
  }
  return sector < kFlashSectorCount ? 128U * 1024U : 0U;
}

constexpr std::uint32_t flash_sector_base(unsigned sector) {
  std::uint32_t base = kFlashBase;
  for (unsigned s = 0U; s < sector && s < kFlashSectorCount; ++s) {
    base += flash_sector_bytes(s);
  }
  return base;
}

// The sector holding a device address, or out_of_range outside the main flash.
constexpr hal::Result<unsigned> flash_sector_of(std::uint32_t address) {
  if (address < kFlashBase || address - kFlashBase >= kFlashBytes) {
    return {0U, hal::Status::out_of_range};
  }
  for (unsigned s = 0U; s < kFlashSectorCount; ++s) {
    if (address - flash_sector_base(s) < flash_sector_bytes(s)) {
      return {s, hal::Status::ok};
    }
  }
  return {0U, hal::Status::out_of_range};
}

// A run of `sectors` equal device sectors from `first_sector`, seen as store addresses
// 0 .. sectors x sector_bytes.
struct StoreWindow {
  unsigned first_sector;
  unsigned sectors;

  constexpr std::uint32_t sector_bytes() const { return flash_sector_bytes(first_sector); }
  constexpr std::uint32_t base() const { return flash_sector_base(first_sector); }
  constexpr std::size_t bytes() const { return static_cast<std::size_t>(sector_bytes()) * sectors; }
  constexpr std::uint32_t end() const { return base() + static_cast<std::uint32_t>(bytes()); }

  // Every sector the same size and all inside the flash.
  constexpr bool valid() const {
    if (sectors == 0U || first_sector + sectors > kFlashSectorCount) {
      return false;
    }
    for (unsigned s = first_sector; s < first_sector + sectors; ++s) {
      if (flash_sector_bytes(s) != sector_bytes()) {
        return false;
      }
    }
    return true;
  }

  // The device address of store bytes [address, address + size), written so that
  // neither the sum nor the size can wrap.
  constexpr hal::Result<std::uint32_t> device_address(std::size_t address, std::size_t size) const {
    if (address > bytes() || size > bytes() - address) {
      return {0U, hal::Status::out_of_range};
    }
    return {base() + static_cast<std::uint32_t>(address), hal::Status::ok};
  }

  // The device sector number (FLASH_CR.SNB) of a store sector.
  constexpr hal::Result<unsigned> device_sector(std::size_t store_sector) const {
    if (store_sector >= sectors) {
      return {0U, hal::Status::out_of_range};
    }
    return {first_sector + static_cast<unsigned>(store_sector), hal::Status::ok};
  }

  // Whether a device address range overlaps the window (the image must not).
  constexpr bool overlaps(std::uint32_t start, std::uint32_t size) const {
    return start < end() && base() < start + size;
  }
};

// --- Programming in 32-bit words (x32 parallelism) -------------------------------------
inline constexpr std::uint32_t kFlashErasedWord = 0xFFFFFFFFU;

// The word to program at the 4-aligned device address `word` for the bytes [first, end),
// where data[0] belongs at `first`: each byte of the range in its lane (little-endian),
// 0xFF in the lanes outside it, which programs nothing there.
constexpr std::uint32_t flash_word_value(std::uint32_t word, std::uint32_t first, std::uint32_t end,
                                         const std::uint8_t* data) {
  std::uint32_t value = kFlashErasedWord;
  for (std::uint32_t b = 0U; b < 4U; ++b) {
    const std::uint32_t at = word + b;
    if (at >= first && at < end) {
      const std::uint32_t shift = 8U * b;
      value &= ~(0xFFU << shift) | (static_cast<std::uint32_t>(data[at - first]) << shift);
    }
  }
  return value;
}

// What a word holds after `value` is programmed over `current`: a program only clears
// bits. Equal to `current` when there is nothing to program.
constexpr std::uint32_t flash_programmed(std::uint32_t current, std::uint32_t value) {
  return current & value;
}

}  // namespace board::stm32f407

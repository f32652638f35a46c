// The emulated board's parameter store: RAM with flash semantics (erase to 0xFF,
// program clears bits), in .noinit so it keeps its contents across a watchdog reset as
// flash would. At power-on (no valid marker) it starts erased.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/mps2/board.hpp"
#include "hal/parameter_store.hpp"

namespace board::mps2 {

struct RamFlashCells {
  std::uint32_t marker;
  std::uint8_t bytes[kParameterSectors * kParameterSectorBytes];
};

class RamFlashStore final : public hal::ParameterStore {
 public:
  explicit RamFlashStore(RamFlashCells& cells);

 private:
  std::size_t do_sector_size() const override { return kParameterSectorBytes; }
  std::size_t do_sector_count() const override { return kParameterSectors; }
  hal::Status do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) override;
  hal::Status do_program(std::size_t address, const std::uint8_t* data, std::size_t size) override;
  hal::Status do_erase_sector(std::size_t sector) override;

  RamFlashCells& cells_;
};

}  // namespace board::mps2

// The non-volatile parameter store as a RAM image with NOR-flash semantics, whose power
// can be cut at any byte of a program or an erase.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

#include "board/sim/board.hpp"
#include "hal/parameter_store.hpp"

namespace board::sim {

class SimParameterStore final : public hal::ParameterStore {
 public:
  static constexpr std::size_t kBytes = kParameterSectorBytes * kParameterSectors;

  SimParameterStore() { image_.fill(0xFF); }

  // Power fails after this many more bytes have been programmed or erased. The byte
  // that would be next is left as it was, the call reports power_lost, and every call
  // after it fails the same way until power is restored.
  void cut_power_after(std::size_t bytes) { budget_ = bytes; }
  void restore_power() {
    budget_.reset();
    powered_ = true;
  }
  bool powered() const { return powered_; }

  const std::array<std::uint8_t, kBytes>& image() const { return image_; }
  std::array<std::uint8_t, kBytes>& image() { return image_; }  // for corruption tests
  std::uint64_t bytes_programmed() const { return programmed_; }
  std::uint64_t sectors_erased() const { return erased_; }
  // Called at each sector erase, before it: a single-bank flash stalls the CPU for the
  // erase, so a test can make time pass here with nothing else running.
  void on_erase(std::function<void()> hook) { erase_hook_ = std::move(hook); }

 private:
  std::size_t do_sector_size() const override { return kParameterSectorBytes; }
  std::size_t do_sector_count() const override { return kParameterSectors; }
  hal::Status do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) override;
  hal::Status do_program(std::size_t address, const std::uint8_t* data, std::size_t size) override;
  hal::Status do_erase_sector(std::size_t sector) override;

  // Spends one byte of the power budget; false once the power is gone.
  bool spend_byte();

  std::array<std::uint8_t, kBytes> image_{};
  std::optional<std::size_t> budget_;
  bool powered_ = true;
  std::uint64_t programmed_ = 0;
  std::uint64_t erased_ = 0;
  std::function<void()> erase_hook_;
};

}  // namespace board::sim

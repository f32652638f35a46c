// Non-volatile parameter storage with flash semantics: erased bytes read 0xFF, a program
// can only clear bits, and erasing works on whole sectors. A power loss during a
// program or an erase leaves whatever had been done up to that byte. Keeping a record
// whole across that (two sectors, checksums, sequence numbers) is the firmware's job.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/status.hpp"

namespace hal {

class ParameterStore {
 public:
  std::size_t sector_size() const { return do_sector_size(); }
  std::size_t sector_count() const { return do_sector_count(); }

  Status read(std::size_t address, std::uint8_t* buffer, std::size_t size) {
    return do_read(address, buffer, size);
  }
  Status program(std::size_t address, const std::uint8_t* data, std::size_t size) {
    return do_program(address, data, size);
  }
  Status erase_sector(std::size_t sector) { return do_erase_sector(sector); }

 protected:
  ParameterStore() = default;
  ~ParameterStore() = default;

 private:
  virtual std::size_t do_sector_size() const = 0;
  virtual std::size_t do_sector_count() const = 0;
  virtual Status do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) = 0;
  virtual Status do_program(std::size_t address, const std::uint8_t* data, std::size_t size) = 0;
  virtual Status do_erase_sector(std::size_t sector) = 0;
};

}  // namespace hal

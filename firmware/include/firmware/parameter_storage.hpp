// The parameters in non-volatile storage: two copies, one per sector, each a record of
// header + values with a CRC-32 over both and a sequence number. A save always writes
// the sector that does not hold the newest valid copy, so a write cut off at any byte
// leaves that copy untouched and loadable. A load takes the newest copy that is whole
// and valid; if there is none it boots on the defaults and says so.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "hal/parameter_store.hpp"

namespace firmware {

enum class StoreOutcome : std::uint8_t {
  loaded,   // a valid copy was found and is in use
  empty,    // both sectors erased: first start, defaults in use
  corrupt,  // no valid copy, but not empty: defaults in use, reported as a fault
  saved,
  write_failed,   // the store refused or lost power; the previous copy is still there
  verify_failed,  // read back different from what was written
  unavailable,    // the store is too small or does not answer
};

struct LoadResult {
  Config config{};
  StoreOutcome outcome = StoreOutcome::unavailable;
  std::uint32_t sequence = 0;  // of the copy in use; 0 for defaults
  // The other sector held neither a valid copy nor nothing: it is damaged (the next save
  // rewrites it). Only with `loaded`.
  bool other_copy_damaged = false;
};

class ParameterStorage {
 public:
  static constexpr std::uint32_t kMagic = 0x50574153U;  // "SAWP"
  static constexpr std::uint16_t kFormatVersion = 2;    // typed words; 1 (all floats) loads too

  explicit ParameterStorage(hal::ParameterStore& store) : store_(store) {}

  LoadResult load();
  // Blocks while the sector is erased and programmed: call it from the background, with
  // the carriage at rest (docs/firmware.md).
  StoreOutcome save(const Config& config);

  std::uint32_t sequence() const { return sequence_; }

 private:
  struct Copy {
    bool valid = false;
    bool erased = false;
    std::uint32_t sequence = 0;
    Config config{};
  };
  Copy read_copy(std::size_t sector);

  hal::ParameterStore& store_;
  std::uint32_t sequence_ = 0;
  int newest_sector_ = -1;
};

}  // namespace firmware

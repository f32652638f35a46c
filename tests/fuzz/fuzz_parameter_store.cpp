// Fuzz target: the parameter store's loader and saver (firmware::ParameterStorage) over
// a flash whose content is the input: two sectors of size / 2 bytes each, so a seed is
// a real store image (a 2 KiB one is the simulated board's 2 x 1 KiB). What must hold:
//  - load() never crashes, and its outcome is loaded, empty, corrupt or unavailable,
//    exactly as an independent reading of the documented record layout says: the
//    newest whole and valid copy (sequence numbers wrap), else empty if both record
//    areas are erased, else corrupt; unavailable only when a sector cannot hold one;
//  - a loaded configuration passes the firmware's own validation and is, bit for bit,
//    the copy it came from; anything else boots on exactly the defaults;
//  - a save then goes to the other sector (the loaded copy stays byte for byte) and
//    loads back bit for bit, one sequence number on;
//  - a save cut off by a power loss at a byte chosen from the input leaves either the
//    previous copy or, if it completed, the new one: never defaults, never a mixture.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/crc32.hpp"
#include "firmware/parameter_storage.hpp"
#include "firmware/parameter_table.hpp"
#include "fuzz_check.hpp"
#include "hal/parameter_store.hpp"

namespace {

using firmware::Config;
using firmware::ParameterStorage;
using firmware::StoreOutcome;
using saw::fuzz::require;

// The record of parameter_storage.cpp, little-endian: magic u32, format version u16,
// parameter count u16, sequence u32, CRC-32 u32 (over the 12 bytes before it and the
// payload), then one word per parameter in table order: in format 2 by its type (a
// float's bits, a count, a flag's 0 or 1), in format 1 a float whatever the type.
constexpr std::size_t kHeaderBytes = 16;
constexpr std::size_t kRecordBytes = kHeaderBytes + 4 * firmware::kParameterCount;

// NOR flash: erased bytes read 0xFF, programming only clears bits, and power can be cut
// after any number of programmed or erased bytes (as board/sim's store, any geometry).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor): final, only ever destroyed as itself
class ImageStore final : public hal::ParameterStore {
 public:
  ImageStore(const std::uint8_t* data, std::size_t size)
      : sector_(size / 2), image_(data, data + 2 * sector_) {}

  void cut_power_after(std::size_t bytes) { budget_ = bytes; }
  void restore_power() { budget_.reset(); }
  const std::vector<std::uint8_t>& image() const { return image_; }

 private:
  std::size_t do_sector_size() const override { return sector_; }
  std::size_t do_sector_count() const override { return 2; }
  hal::Status do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) override {
    if (address > image_.size() || size > image_.size() - address) {
      return hal::Status::out_of_range;
    }
    for (std::size_t i = 0; i < size; ++i) {
      buffer[i] = image_[address + i];
    }
    return hal::Status::ok;
  }
  hal::Status do_program(std::size_t address, const std::uint8_t* data, std::size_t size) override {
    if (address > image_.size() || size > image_.size() - address) {
      return hal::Status::out_of_range;
    }
    for (std::size_t i = 0; i < size; ++i) {
      if (!spend_byte()) {
        return hal::Status::power_lost;
      }
      image_[address + i] &= data[i];
    }
    return hal::Status::ok;
  }
  hal::Status do_erase_sector(std::size_t sector) override {
    if (sector >= 2) {
      return hal::Status::out_of_range;
    }
    for (std::size_t i = 0; i < sector_; ++i) {
      if (!spend_byte()) {
        return hal::Status::power_lost;
      }
      image_[sector * sector_ + i] = 0xFFU;
    }
    return hal::Status::ok;
  }
  bool spend_byte() {
    if (!budget_) {
      return true;
    }
    if (*budget_ == 0) {
      return false;
    }
    --*budget_;
    return true;
  }

  std::size_t sector_;
  std::vector<std::uint8_t> image_;
  std::optional<std::size_t> budget_;
};

unsigned get16(const std::uint8_t* p) {
  return static_cast<unsigned>(p[0]) | static_cast<unsigned>(p[1]) << 8U;
}

std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8U |
         static_cast<std::uint32_t>(p[2]) << 16U | static_cast<std::uint32_t>(p[3]) << 24U;
}

bool same(const Config& a, const Config& b) {
  for (const firmware::ParameterInfo& p : firmware::kParameters) {
    if (p.field.word(a) != p.field.word(b)) {
      return false;
    }
  }
  return true;
}

// One parameter's word into `c`, as the layout defines it.
bool reference_word(const firmware::ParameterInfo& p, unsigned version, std::uint32_t word,
                    Config& c) {
  using firmware::ParameterType;
  const ParameterType type = p.field.type();
  if (version == 1U) {
    const auto v = std::bit_cast<float>(word);
    const bool whole = v >= 0.0F && v < 4294967296.0F && std::floor(v) == v;
    if (type != ParameterType::real && (!whole || (type == ParameterType::flag && v > 1.0F))) {
      return false;
    }
    p.field.set(c, v);
    return true;
  }
  if (type == ParameterType::flag && word > 1U) {
    return false;
  }
  if (type == ParameterType::real) {
    p.field.set(c, std::bit_cast<float>(word));
  } else if (type == ParameterType::count) {
    // Exact for every count the limits allow; a larger one fails validation either way.
    p.field.set(c, static_cast<float>(word));
  } else {
    p.field.set(c, word == 1U ? 1.0F : 0.0F);
  }
  return true;
}

struct Copy {
  std::uint32_t sequence;
  Config config;
};

// One sector's record, read from the layout, not through the code under test.
std::optional<Copy> reference_copy(const std::vector<std::uint8_t>& image, std::size_t base) {
  const std::uint8_t* r = image.data() + base;
  const std::uint32_t crc =
      firmware::crc32(r + kHeaderBytes, kRecordBytes - kHeaderBytes, firmware::crc32(r, 12));
  const unsigned version = get16(r + 4);
  const bool header_ok = get32(r) == ParameterStorage::kMagic && (version == 1U || version == 2U) &&
                         get16(r + 6) == firmware::kParameterCount && get32(r + 12) == crc;
  if (!header_ok) {
    return std::nullopt;
  }
  Copy c{get32(r + 8), Config{}};
  for (std::size_t i = 0; i < firmware::kParameterCount; ++i) {
    if (!reference_word(firmware::kParameters[i], version, get32(r + kHeaderBytes + 4 * i),
                        c.config)) {
      return std::nullopt;  // a word its parameter's type cannot hold
    }
  }
  if (firmware::validate(c.config).error != firmware::ConfigError::none) {
    return std::nullopt;  // whole, but a value this firmware refuses
  }
  return c;
}

bool erased(const std::vector<std::uint8_t>& image, std::size_t base) {
  for (std::size_t i = 0; i < kRecordBytes; ++i) {
    if (image[base + i] != 0xFFU) {
      return false;
    }
  }
  return true;
}

// Where the copy a load used lies: sector 0 if its record is that copy (the load
// prefers it on a tie), else sector 1.
std::size_t base_of(const std::vector<std::uint8_t>& image, std::size_t sector,
                    const firmware::LoadResult& r) {
  const std::optional<Copy> a = reference_copy(image, 0);
  return a && a->sequence == r.sequence && same(a->config, r.config) ? 0 : sector;
}

bool sector_unchanged(const std::vector<std::uint8_t>& before,
                      const std::vector<std::uint8_t>& after, std::size_t base,
                      std::size_t sector) {
  for (std::size_t i = base; i < base + sector; ++i) {
    if (before[i] != after[i]) {
      return false;
    }
  }
  return true;
}

// What the documented layout says the load must find.
void check_against_layout(const std::vector<std::uint8_t>& image, std::size_t sector,
                          const firmware::LoadResult& loaded) {
  const StoreOutcome o = loaded.outcome;
  const std::optional<Copy> a = reference_copy(image, 0);
  const std::optional<Copy> b = reference_copy(image, sector);
  const auto newer = [](std::uint32_t x, std::uint32_t y) {
    return static_cast<std::int32_t>(x - y) > 0;
  };
  if (!a && !b) {
    const bool blank = erased(image, 0) && erased(image, sector);
    require(o == (blank ? StoreOutcome::empty : StoreOutcome::corrupt),
            "no valid copy: empty when both record areas are erased, corrupt otherwise");
    require(same(loaded.config, Config{}) && loaded.sequence == 0,
            "without a valid copy the firmware boots on exactly the defaults");
    return;
  }
  require(o == StoreOutcome::loaded, "a valid copy is loaded");
  const bool a_wins = a && (!b || !newer(b->sequence, a->sequence));
  const bool b_wins = b && (!a || !newer(a->sequence, b->sequence));
  const bool from_a = a_wins && same(loaded.config, a->config) && loaded.sequence == a->sequence;
  const bool from_b = b_wins && same(loaded.config, b->config) && loaded.sequence == b->sequence;
  require(from_a || from_b, "the load takes the newest valid copy, bit for bit");
  require(firmware::validate(loaded.config).error == firmware::ConfigError::none,
          "a loaded configuration passes the firmware's validation");
  for (const firmware::ParameterInfo& p : firmware::kParameters) {
    require(std::isfinite(p.field.get(loaded.config)), "a loaded parameter is finite");
  }
}

// The save goes to the other sector, so the copy in use survives a failed one.
void check_save_spares_copy(ImageStore& store, ParameterStorage& storage, std::size_t sector,
                            const firmware::LoadResult& loaded) {
  const std::vector<std::uint8_t> before = store.image();
  require(storage.save(loaded.config) == StoreOutcome::saved, "a save to a sound store succeeds");
  if (loaded.outcome == StoreOutcome::loaded) {
    require(sector_unchanged(before, store.image(), base_of(before, sector, loaded), sector),
            "a save never touches the sector of the copy in use");
  }
}

// A save cut short at a byte the input chooses, of the erase and both programs.
void check_cut_save(const std::uint8_t* data, std::size_t size, ImageStore& store,
                    ParameterStorage& reader, std::size_t sector,
                    const firmware::LoadResult& back) {
  Config next = back.config;
  next.current_setpoint_a = next.current_setpoint_a == 15.0F ? 16.0F : 15.0F;
  const std::size_t total = sector + kRecordBytes;
  const std::size_t cut = firmware::crc32(data, size, 0) % (total + 1);
  const std::vector<std::uint8_t> saved_image = store.image();
  store.cut_power_after(cut);
  const StoreOutcome cut_save = reader.save(next);
  store.restore_power();
  require(cut_save == (cut < total ? StoreOutcome::write_failed : StoreOutcome::saved),
          "a save fails exactly when its power is cut");
  require(sector_unchanged(saved_image, store.image(), base_of(saved_image, sector, back), sector),
          "a cut save leaves the previous copy's sector as it was");
  ParameterStorage after(store);
  const firmware::LoadResult survived = after.load();
  require(survived.outcome == StoreOutcome::loaded, "a power cut never loses the previous copy");
  require(same(survived.config, cut < total ? back.config : next),
          "after a power cut the store holds the old copy or the new one, never a mixture");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ImageStore store(data, size);
  const std::size_t sector = size / 2;
  ParameterStorage storage(store);
  const firmware::LoadResult loaded = storage.load();
  const StoreOutcome o = loaded.outcome;
  require(o == StoreOutcome::loaded || o == StoreOutcome::empty || o == StoreOutcome::corrupt ||
              o == StoreOutcome::unavailable,
          "a load is loaded, empty, corrupt or unavailable");
  require(loaded.sequence == storage.sequence(), "the load reports the sequence it keeps");
  if (sector < kRecordBytes) {
    require(o == StoreOutcome::unavailable, "a sector too small for a record is unavailable");
    require(same(loaded.config, Config{}), "an unavailable store boots on the defaults");
    require(storage.save(Config{}) == StoreOutcome::unavailable, "nor can it be saved to");
    return 0;
  }
  check_against_layout(store.image(), sector, loaded);

  // Round trip: the save loads back as it was.
  check_save_spares_copy(store, storage, sector, loaded);
  ParameterStorage reader(store);
  const firmware::LoadResult back = reader.load();
  require(back.outcome == StoreOutcome::loaded && same(back.config, loaded.config),
          "a saved configuration loads back bit for bit");
  require(back.sequence == loaded.sequence + 1U, "each save is one sequence number on");
  check_cut_save(data, size, store, reader, sector, back);
  return 0;
}

#include "board/stm32f407/flash_store.hpp"

#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::write32;
namespace fl = reg::flash;

constexpr std::uint32_t kPsize = fl::kPsizeX32 << fl::kCrPsizeShift;
constexpr std::uint32_t kErased = 0xFFFFFFFFU;

bool unlock() {
  if ((read32(fl::kCr) & fl::kCrLock) != 0U) {
    write32(fl::kKeyr, fl::kKey1);
    write32(fl::kKeyr, fl::kKey2);
  }
  return (read32(fl::kCr) & fl::kCrLock) == 0U;  // a wrong sequence locks until reset
}

void lock() {
  write32(fl::kCr, fl::kCrLock);
}  // also drops PG and SER

// The ART data cache does not see program and erase: it is off while they run and reset
// before it comes back, so no read returns a line cached before the change.
void data_cache_off() {
  cortex_m::clear_bits32(fl::kAcr, fl::kAcrDcen);
}
void data_cache_reset_on() {
  cortex_m::set_bits32(fl::kAcr, fl::kAcrDcrst);
  cortex_m::clear_bits32(fl::kAcr, fl::kAcrDcrst);
  cortex_m::set_bits32(fl::kAcr, fl::kAcrDcen);
}

void clear_flags() {
  write32(fl::kSr, fl::kSrErrors | fl::kSrEop);
}  // write 1 to clear

// The flash reads as memory; words are read aligned and split, so only mmio's 32-bit
// access is needed.
std::uint8_t byte_at(std::uint32_t address) {
  const std::uint32_t word = read32(address & ~3U);
  return static_cast<std::uint8_t>(word >> (8U * (address & 3U)));
}

}  // namespace

hal::Status FlashParameterStore::finish(hal::Duration budget) {
  const hal::Instant start = clock_.now();
  const std::uint32_t polls = polls_for(static_cast<std::uint32_t>(budget.count_us()), kSysclkHz);
  bool idle = false;
  for (std::uint32_t i = 0U; i <= polls; ++i) {
    if ((read32(fl::kSr) & fl::kSrBsy) == 0U) {
      idle = true;
      break;
    }
    if (clock_.now() - start > budget) {
      break;
    }
  }
  const std::uint32_t errors = read32(fl::kSr) & fl::kSrErrors;
  clear_flags();
  if (!idle) {
    return hal::Status::timeout;
  }
  return errors == 0U ? hal::Status::ok : hal::Status::unavailable;
}

hal::Status FlashParameterStore::do_read(std::size_t address, std::uint8_t* buffer,
                                         std::size_t size) {
  const hal::Result<std::uint32_t> where = kParameterWindow.device_address(address, size);
  if (!where.ok() || (buffer == nullptr && size > 0U)) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < size; ++i) {
    buffer[i] = byte_at(where.value + static_cast<std::uint32_t>(i));
  }
  return hal::Status::ok;
}

hal::Status FlashParameterStore::program_word(std::uint32_t address, std::uint32_t value) {
  const std::uint32_t current = read32(address);
  const std::uint32_t target = current & value;
  if (target == current) {
    return hal::Status::ok;  // no bit to clear: leave the cells alone
  }
  write32(address, value);  // a 1 leaves its bit as it is
  const hal::Status status = finish(kFlashWordBudget);
  if (status != hal::Status::ok) {
    return status;
  }
  return read32(address) == target ? hal::Status::ok : hal::Status::unavailable;
}

hal::Status FlashParameterStore::do_program(std::size_t address, const std::uint8_t* data,
                                            std::size_t size) {
  const hal::Result<std::uint32_t> where = kParameterWindow.device_address(address, size);
  if (!where.ok() || (data == nullptr && size > 0U)) {
    return hal::Status::out_of_range;
  }
  if (size == 0U) {
    return hal::Status::ok;
  }
  clear_flags();  // stale flags from before would fail this operation
  if (finish(kFlashWordBudget) != hal::Status::ok || !unlock()) {
    return hal::Status::unavailable;  // busy from before, or the interface stays locked
  }
  data_cache_off();
  write32(fl::kCr, kPsize | fl::kCrPg);
  const std::uint32_t first = where.value;
  const std::uint32_t end = first + static_cast<std::uint32_t>(size);
  hal::Status status = hal::Status::ok;
  for (std::uint32_t word = first & ~3U; word < end && status == hal::Status::ok; word += 4U) {
    std::uint32_t value = kErased;
    for (std::uint32_t b = 0U; b < 4U; ++b) {
      const std::uint32_t at = word + b;
      if (at >= first && at < end) {
        const std::uint32_t shift = 8U * b;
        value &= ~(0xFFU << shift) | (static_cast<std::uint32_t>(data[at - first]) << shift);
      }
    }
    status = program_word(word, value);
  }
  lock();
  data_cache_reset_on();
  return status;
}

hal::Status FlashParameterStore::do_erase_sector(std::size_t sector) {
  const hal::Result<unsigned> device = kParameterWindow.device_sector(sector);
  if (!device.ok()) {
    return hal::Status::out_of_range;
  }
  clear_flags();  // stale flags from before would fail this operation
  if (finish(kFlashWordBudget) != hal::Status::ok || !unlock()) {
    return hal::Status::unavailable;
  }
  data_cache_off();
  // The erase stalls every fetch from flash, the loop interrupts' included: hold the
  // watchdog off for it, and put the loop timeout back as soon as it is done.
  const bool stretch = watchdog_.started();
  const hal::Duration loop_timeout = watchdog_.timeout();
  if (stretch) {
    watchdog_.set_timeout(kWatchdogEraseTimeout);
  }
  const std::uint32_t select = kPsize | fl::kCrSer | (device.value << fl::kCrSnbShift);
  write32(fl::kCr, select);
  write32(fl::kCr, select | fl::kCrStrt);
  hal::Status status = finish(kFlashEraseBudget);
  if (stretch) {
    watchdog_.set_timeout(loop_timeout);
  }
  lock();
  data_cache_reset_on();
  if (status != hal::Status::ok) {
    return status;
  }
  // Blank check: an erase that reported success but left a programmed word is a fault.
  const std::uint32_t base = kParameterWindow.base() +
                             kParameterWindow.sector_bytes() * static_cast<std::uint32_t>(sector);
  for (std::uint32_t a = base; a < base + kParameterWindow.sector_bytes(); a += 4U) {
    if (read32(a) != kErased) {
      return hal::Status::unavailable;
    }
  }
  return hal::Status::ok;
}

}  // namespace board::stm32f407

#include "board/stm32f407/flash_store.hpp"

#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::write32;
namespace fl = reg::flash;

constexpr std::uint32_t kPsize = fl::kPsizeX32 << fl::kCrPsizeShift;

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

// After a program or an erase. FLASH_CR cannot be written while BSY is set (the write
// would stall the bus until the operation ends, the loops with it), so after a BSY
// timeout the interface is left unlocked: the next operation finds it busy, or finds it
// idle and locks it at its own end. The data cache comes back either way (it is FLASH_ACR).
void end_operation(hal::Status status) {
  if (status != hal::Status::timeout) {
    lock();
  }
  data_cache_reset_on();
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
  const std::uint32_t target = flash_programmed(current, value);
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
    status = program_word(word, flash_word_value(word, first, end, data));
  }
  end_operation(status);
  return status;
}

hal::Status FlashParameterStore::do_erase_sector(std::size_t sector) {
  const hal::Result<unsigned> device = kParameterWindow.device_sector(sector);
  if (!device.ok()) {
    return hal::Status::out_of_range;
  }
  clear_flags();  // stale flags from before would fail this operation
  if (finish(kFlashWordBudget) != hal::Status::ok) {
    return hal::Status::unavailable;  // busy from before
  }
  // The erase stalls every fetch from flash, the loop interrupts' included: the watchdog
  // is held off for it, and the loop timeout put back as soon as it is done. Without the
  // stretch the stall would reset the controller, so no stretch, no erase.
  const bool stretch = watchdog_.started();
  const hal::Duration loop_timeout = watchdog_.timeout();
  if (stretch && watchdog_.set_timeout(kWatchdogEraseTimeout) != hal::Status::ok) {
    static_cast<void>(restore_watchdog(loop_timeout));  // undo whatever half of it took
    return hal::Status::unavailable;
  }
  hal::Status status = unlock() ? hal::Status::ok : hal::Status::unavailable;
  if (status == hal::Status::ok) {
    data_cache_off();
    const std::uint32_t select = kPsize | fl::kCrSer | (device.value << fl::kCrSnbShift);
    write32(fl::kCr, select);
    write32(fl::kCr, select | fl::kCrStrt);
    status = finish(kFlashEraseBudget);
    end_operation(status);
  }
  // A watchdog left at 2 s is a fault of its own, even after a good erase.
  const hal::Status restored = stretch ? restore_watchdog(loop_timeout) : hal::Status::ok;
  if (status != hal::Status::ok) {
    return status;
  }
  if (restored != hal::Status::ok) {
    return restored;
  }
  // Blank check: an erase that reported success but left a programmed word is a fault.
  const std::uint32_t base = kParameterWindow.base() +
                             kParameterWindow.sector_bytes() * static_cast<std::uint32_t>(sector);
  for (std::uint32_t a = base; a < base + kParameterWindow.sector_bytes(); a += 4U) {
    if (read32(a) != kFlashErasedWord) {
      return hal::Status::unavailable;
    }
  }
  return hal::Status::ok;
}

hal::Status FlashParameterStore::restore_watchdog(hal::Duration loop_timeout) {
  if (watchdog_.set_timeout(loop_timeout) == hal::Status::ok) {
    return hal::Status::ok;
  }
  return watchdog_.set_timeout(loop_timeout);  // once more, then it is the caller's failure
}

}  // namespace board::stm32f407

// The parameter store in flash sectors 1 and 2 (board.hpp, kParameterWindow), with flash
// semantics: an erase sets a whole sector to 0xFF, a program only clears bits. Words are
// programmed 32 bits at a time (x32 parallelism at 3.3 V); a range that starts or ends
// inside a word programs 0xFF into the bytes outside it, which leaves them as they are.
//
// The F407's flash is a single bank, so while it erases or programs every fetch from it
// waits: the loops stall for the erase, 250 ms typical. The firmware saves only with the
// carriage at rest; this driver stretches the watchdog over the erase so the stall does
// not reset the controller. An erase is refused (unavailable) when the watchdog does not
// take the stretch, and fails (with the watchdog's status) when the loop timeout cannot
// be put back after it, even on a second try. Every wait is bounded by the clock and by a
// poll count.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/watchdog.hpp"
#include "hal/parameter_store.hpp"
#include "hal/services.hpp"

namespace board::stm32f407 {

class FlashParameterStore final : public hal::ParameterStore {
 public:
  constexpr FlashParameterStore(hal::Clock& clock, IndependentWatchdog& watchdog)
      : clock_(clock), watchdog_(watchdog) {}

 private:
  std::size_t do_sector_size() const override { return kParameterWindow.sector_bytes(); }
  std::size_t do_sector_count() const override { return kParameterWindow.sectors; }
  hal::Status do_read(std::size_t address, std::uint8_t* buffer, std::size_t size) override;
  hal::Status do_program(std::size_t address, const std::uint8_t* data, std::size_t size) override;
  hal::Status do_erase_sector(std::size_t sector) override;

  // Waits for BSY to clear within `budget`, then reports and clears the error flags.
  hal::Status finish(hal::Duration budget);
  hal::Status program_word(std::uint32_t address, std::uint32_t value);
  // The loop timeout back after an erase, tried twice.
  hal::Status restore_watchdog(hal::Duration loop_timeout);

  hal::Clock& clock_;
  IndependentWatchdog& watchdog_;
};

}  // namespace board::stm32f407

// The independent watchdog on the LSI. Once started nothing stops it; the firmware
// services it at the end of a healthy 40 ms tick. The parameter store stretches its
// timeout around a sector erase, which stalls the loops (flash_store.hpp).
#pragma once

#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "hal/services.hpp"

namespace board::stm32f407 {

class IndependentWatchdog final : public hal::Watchdog {
 public:
  // Reprograms a running watchdog and reloads it; does nothing before start(). Safe
  // against the loop interrupt's service() in between. ok only once PR and RLR read back
  // as written; otherwise the hardware may hold the old values or half of the new ones.
  hal::Status set_timeout(hal::Duration timeout);
  // The last timeout the hardware accepted (zero if none was).
  hal::Duration timeout() const { return timeout_; }
  bool started() const { return started_; }

 private:
  // Starts the counter (which also starts the LSI), then the prescaler and reload.
  hal::Status do_start(hal::Duration timeout) override;
  void do_service() override;

  hal::Duration timeout_{};
  bool started_ = false;
};

}  // namespace board::stm32f407

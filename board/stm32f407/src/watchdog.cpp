#include "board/stm32f407/watchdog.hpp"

#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/wait.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::write32;
namespace iwdg = reg::iwdg;

// PR and RLR reach the LSI domain within a few LSI cycles (RM0090 21.3.4); 1 ms covers
// that at the slowest LSI with a wide margin.
constexpr std::uint32_t kUpdateBudgetUs = 1000U;

hal::Status program(WatchdogSetting s) {
  write32(iwdg::kKr, iwdg::kKeyUnlock);
  write32(iwdg::kPr, s.pr);
  write32(iwdg::kRlr, s.reload);
  const bool updated =
      wait_for(iwdg::kSr, iwdg::kSrPvu | iwdg::kSrRvu, 0U, polls_for(kUpdateBudgetUs, kSysclkHz));
  write32(iwdg::kKr, iwdg::kKeyReload);  // also locks PR and RLR again
  return updated ? hal::Status::ok : hal::Status::timeout;
}

}  // namespace

hal::Status IndependentWatchdog::do_start(hal::Duration timeout) {
  const hal::Result<WatchdogSetting> s = iwdg_setting(timeout.count_us(), kLsiHz);
  if (!s.ok()) {
    return hal::Status::out_of_range;
  }
  // Stopped with the core when a debugger halts it, so a breakpoint does not reset.
  cortex_m::set_bits32(reg::dbgmcu::kApb1Fz, reg::dbgmcu::kIwdgStop);
  write32(iwdg::kKr, iwdg::kKeyStart);
  started_ = true;
  timeout_ = timeout;
  // If the new values never reach the LSI domain the reset values stay (512 ms): the
  // watchdog still guards, only more slowly, and start() says it failed.
  return program(s.value);
}

hal::Status IndependentWatchdog::set_timeout(hal::Duration timeout) {
  if (!started_) {
    return hal::Status::unavailable;
  }
  const hal::Result<WatchdogSetting> s = iwdg_setting(timeout.count_us(), kLsiHz);
  if (!s.ok()) {
    return hal::Status::out_of_range;
  }
  timeout_ = timeout;
  return program(s.value);
}

void IndependentWatchdog::do_service() {
  write32(iwdg::kKr, iwdg::kKeyReload);
}

}  // namespace board::stm32f407

#include "board/stm32f407/watchdog.hpp"

#include "board/cortex_m/core.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/wait.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::write32;
namespace iwdg = reg::iwdg;

// PR and RLR reach the LSI domain within a few LSI cycles (RM0090 21.3.4); 1 ms covers
// that at the slowest LSI with a wide margin.
constexpr std::uint32_t kUpdateBudgetUs = 1000U;
constexpr std::uint32_t kUpdating = iwdg::kSrPvu | iwdg::kSrRvu;

// Interrupts masked for a scope, and left as they were found (PRIMASK saved): the
// background may already hold them masked.
class InterruptsMasked {
 public:
  InterruptsMasked() {
    asm volatile("mrs %0, primask" : "=r"(primask_)::"memory");
    cortex_m::disable_interrupts();
  }
  ~InterruptsMasked() {
    if ((primask_ & 1U) == 0U) {
      cortex_m::enable_interrupts();
    }
  }
  InterruptsMasked(const InterruptsMasked&) = delete;
  InterruptsMasked& operator=(const InterruptsMasked&) = delete;
  InterruptsMasked(InterruptsMasked&&) = delete;
  InterruptsMasked& operator=(InterruptsMasked&&) = delete;

 private:
  std::uint32_t primask_ = 0U;
};

// The LSI domain takes new values only once the previous update is through (PVU, RVU
// clear), and only between the unlock key and the next key: the 40 ms interrupt services
// the watchdog with the reload key, which locks PR and RLR again, so nothing may run
// between the unlock and the two writes. The update itself is waited for with
// interrupts on (it takes up to a few LSI cycles, far longer than the link's byte time),
// and the values the domain holds afterwards are read back: a write that did not take
// is a failure, never silently the old timeout.
hal::Status program(WatchdogSetting s) {
  const std::uint32_t polls = polls_for(kUpdateBudgetUs, kSysclkHz);
  if (!wait_for(iwdg::kSr, kUpdating, 0U, polls)) {
    return hal::Status::timeout;
  }
  {
    const InterruptsMasked masked;
    write32(iwdg::kKr, iwdg::kKeyUnlock);
    write32(iwdg::kPr, s.pr);
    write32(iwdg::kRlr, s.reload);
  }
  const bool updated = wait_for(iwdg::kSr, kUpdating, 0U, polls);
  const bool accepted = updated && (read32(iwdg::kPr) & iwdg::kPrMask) == s.pr &&
                        (read32(iwdg::kRlr) & iwdg::kRlrMask) == s.reload;
  write32(iwdg::kKr, iwdg::kKeyReload);  // the counter starts over from the new reload
  if (!updated) {
    return hal::Status::timeout;
  }
  return accepted ? hal::Status::ok : hal::Status::unavailable;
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
  // If the new values never reach the LSI domain the reset values stay (512 ms): the
  // watchdog still guards, only more slowly, start() says it failed, and timeout()
  // does not claim the value that was asked for.
  const hal::Status status = program(s.value);
  if (status == hal::Status::ok) {
    timeout_ = timeout;
  }
  return status;
}

hal::Status IndependentWatchdog::set_timeout(hal::Duration timeout) {
  if (!started_) {
    return hal::Status::unavailable;
  }
  const hal::Result<WatchdogSetting> s = iwdg_setting(timeout.count_us(), kLsiHz);
  if (!s.ok()) {
    return hal::Status::out_of_range;
  }
  const hal::Status status = program(s.value);
  if (status == hal::Status::ok) {
    timeout_ = timeout;
  }
  return status;
}

void IndependentWatchdog::do_service() {
  write32(iwdg::kKr, iwdg::kKeyReload);
}

}  // namespace board::stm32f407

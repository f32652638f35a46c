#include "board/stm32f407/timers.hpp"

#include "board/cortex_m/core.hpp"
#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::with_field;
using cortex_m::write32;
namespace tim = reg::tim;

constexpr cortex_m::Address kTim2 = tim::kTim2;
constexpr cortex_m::Address kTim5 = tim::kTim5;
constexpr std::uint32_t kMaxDivider = 255U;

void enable_apb1(std::uint32_t bits) {
  cortex_m::set_bits32(reg::rcc::kApb1enr, bits);
  static_cast<void>(read32(reg::rcc::kApb1enr));  // the clock is on after this read
}

}  // namespace

// --- PendedTimer ---------------------------------------------------------------------

hal::Status PendedTimer::do_start(hal::Duration period, hal::Callback callback) {
  if (period <= hal::Duration{} || period % kSpeedLoopPeriod != hal::Duration{} ||
      period / kSpeedLoopPeriod > kMaxDivider) {
    return hal::Status::out_of_range;
  }
  do_stop();
  callback_ = callback;
  divider_ = static_cast<std::uint32_t>(period / kSpeedLoopPeriod);
  cortex_m::nvic_set_priority(kTim7Irq, kLoadLoopPriority);
  cortex_m::nvic_enable(kTim7Irq);
  running_.store(true, std::memory_order_release);  // the base interrupt sees it whole
  return hal::Status::ok;
}

void PendedTimer::do_stop() {
  running_.store(false, std::memory_order_release);
  cortex_m::nvic_disable(kTim7Irq);
}

void PendedTimer::on_base_tick(std::uint32_t base_ticks, hal::Duration base_period) const {
  // A base running at another period would make this another rate: pend nothing, so the
  // firmware sees a stalled load loop (loop_overrun) instead of a wrong one.
  if (!running_.load(std::memory_order_acquire) || base_period != kSpeedLoopPeriod ||
      base_ticks % divider_ != 0U) {
    return;
  }
  cortex_m::nvic_set_pending(kTim7Irq);
}

// --- LoopTimer -----------------------------------------------------------------------

hal::Status LoopTimer::do_start(hal::Duration period, hal::Callback callback) {
  const hal::Result<TimerSetting> s =
      periodic_timer(kApb1TimerHz, kLoopTimerTickHz, period.count_us(), 32U);
  if (!s.ok() || s.value.arr < kAdcLeadUs) {
    return hal::Status::out_of_range;
  }
  do_stop();
  enable_apb1(reg::rcc::kApb1Tim2);
  callback_ = callback;
  period_ = period;
  ticks_ = 0;
  write32(kTim2 + tim::kPsc, s.value.psc);
  write32(kTim2 + tim::kArr, s.value.arr);
  // TRGO = OC1REF, which PWM mode 2 raises when CNT reaches CCR1: kAdcLeadUs before
  // the overflow that raises the interrupt.
  write32(kTim2 + tim::kCcr1, s.value.arr + 1U - kAdcLeadUs);
  write32(kTim2 + tim::kCcmr1,
          (tim::kOcmPwm2 << tim::kCcmr1Oc1mShift) | tim::kCcmr1Oc1pe);  // CC1 an output
  write32(kTim2 + tim::kCr2, tim::kMmsOc1ref << tim::kCr2MmsShift);
  write32(kTim2 + tim::kCr1, tim::kCr1Urs | tim::kCr1Arpe);
  write32(kTim2 + tim::kEgr, tim::kEgrUg);  // load PSC and the preloads now
  write32(kTim2 + tim::kSr, 0U);            // UG raised no flag (URS), but be sure
  write32(kTim2 + tim::kDier, tim::kDierUie);
  cortex_m::nvic_set_priority(kTim2Irq, kSpeedLoopPriority);
  cortex_m::nvic_enable(kTim2Irq);
  cortex_m::set_bits32(kTim2 + tim::kCr1, tim::kCr1Cen);
  return hal::Status::ok;
}

void LoopTimer::do_stop() {
  cortex_m::clear_bits32(kTim2 + tim::kCr1, tim::kCr1Cen);
  write32(kTim2 + tim::kDier, 0U);
  cortex_m::nvic_disable(kTim2Irq);
}

void LoopTimer::on_interrupt() {
  // SR bits are cleared by writing 0 and unaffected by 1: no read-modify-write.
  write32(kTim2 + tim::kSr, ~tim::kSrUif);
  ++ticks_;
  callback_();
  follower_.on_base_tick(ticks_, period_);
}

// --- MicrosecondClock ----------------------------------------------------------------

void MicrosecondClock::start() {
  enable_apb1(reg::rcc::kApb1Tim5);
  write32(kTim5 + tim::kCr1, 0U);
  write32(kTim5 + tim::kPsc, kApb1TimerHz / kHzPerMhz - 1U);
  write32(kTim5 + tim::kArr, 0xFFFFFFFFU);
  write32(kTim5 + tim::kCr1, tim::kCr1Urs);
  write32(kTim5 + tim::kEgr, tim::kEgrUg);  // the prescaler takes effect now
  write32(kTim5 + tim::kCnt, 0U);
  write32(kTim5 + tim::kSr, 0U);
  write32(kTim5 + tim::kDier, tim::kDierUie);
  cortex_m::nvic_set_priority(kTim5Irq, kClockWrapPriority);
  cortex_m::nvic_enable(kTim5Irq);
  cortex_m::set_bits32(kTim5 + tim::kCr1, tim::kCr1Cen);
  started_ = true;
}

void MicrosecondClock::on_interrupt() {
  write32(kTim5 + tim::kSr, ~tim::kSrUif);
  wraps_.fetch_add(1U, std::memory_order_release);
}

hal::Instant MicrosecondClock::do_now() {
  if (!started_) {
    return hal::Instant{};
  }
  // The wrap interrupt preempts every caller, so the count changes under a reader at
  // most once per 71 minutes: a changed count means one retry. A wrap flag still set
  // with a small counter is a wrap whose interrupt has not run yet (interrupts masked,
  // or the cycles before its entry).
  std::uint32_t high = 0;
  std::uint32_t low = 0;
  bool pending = false;
  for (int attempt = 0; attempt < 2; ++attempt) {
    high = wraps_.load(std::memory_order_acquire);
    low = read32(kTim5 + tim::kCnt);
    pending = (read32(kTim5 + tim::kSr) & tim::kSrUif) != 0U;
    if (wraps_.load(std::memory_order_acquire) == high) {
      break;
    }
  }
  const std::uint64_t wraps = high + ((pending && low < 0x80000000U) ? 1ULL : 0ULL);
  const std::uint64_t us = (wraps << 32U) | low;
  return hal::Instant::from_boot(hal::Duration::microseconds(static_cast<std::int64_t>(us)));
}

}  // namespace board::stm32f407

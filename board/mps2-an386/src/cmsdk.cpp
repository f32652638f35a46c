#include "board/mps2/cmsdk.hpp"

#include "board/cortex_m/core.hpp"
#include "board/cortex_m/mmio.hpp"

namespace board::mps2 {
namespace {

using cortex_m::read32;
using cortex_m::write32;

// UART
constexpr std::uintptr_t kUartData = 0x00;
constexpr std::uintptr_t kUartState = 0x04;
constexpr std::uintptr_t kUartCtrl = 0x08;
constexpr std::uintptr_t kUartIntStatus = 0x0C;
constexpr std::uintptr_t kUartBaudDiv = 0x10;
constexpr std::uint32_t kStateTxFull = 1U << 0U;
constexpr std::uint32_t kStateRxFull = 1U << 1U;
constexpr std::uint32_t kStateRxOverrun = 1U << 3U;
constexpr std::uint32_t kCtrlTxEnable = 1U << 0U;
constexpr std::uint32_t kCtrlRxEnable = 1U << 1U;
constexpr std::uint32_t kCtrlRxInterrupt = 1U << 3U;
constexpr std::uint32_t kIntRx = 1U << 1U;

// Timer
constexpr std::uintptr_t kTimerCtrl = 0x00;
constexpr std::uintptr_t kTimerValue = 0x04;
constexpr std::uintptr_t kTimerReload = 0x08;
constexpr std::uintptr_t kTimerIntClear = 0x0C;
constexpr std::uint32_t kTimerEnable = 1U << 0U;
constexpr std::uint32_t kTimerInterrupt = 1U << 3U;

// Dual timer, first half
constexpr std::uintptr_t kDualLoad = 0x00;
constexpr std::uintptr_t kDualValue = 0x04;
constexpr std::uintptr_t kDualControl = 0x08;
constexpr std::uint32_t kDualEnable = 1U << 7U;
constexpr std::uint32_t kDual32Bit = 1U << 1U;  // free-running mode, prescale 1

// Watchdog
constexpr std::uintptr_t kWdogLoad = 0x000;
constexpr std::uintptr_t kWdogControl = 0x008;
constexpr std::uintptr_t kWdogIntClear = 0x00C;
constexpr std::uintptr_t kWdogLock = 0xC00;
constexpr std::uint32_t kWdogUnlockKey = 0x1ACCE551U;
constexpr std::uint32_t kWdogInterruptEnable = 1U << 0U;
constexpr std::uint32_t kWdogResetEnable = 1U << 1U;

constexpr std::uint32_t kTicksPerUs = kSystemClockHz / 1'000'000U;

}  // namespace

void CmsdkUart::start(std::uint32_t baud, unsigned rx_irq, bool rx_interrupt) {
  write32(base_ + kUartBaudDiv, baud_divider(baud));
  write32(base_ + kUartCtrl,
          kCtrlTxEnable | kCtrlRxEnable | (rx_interrupt ? kCtrlRxInterrupt : 0U));
  if (rx_interrupt) {
    cortex_m::nvic_set_priority(rx_irq, kUartRxPriority);
    cortex_m::nvic_enable(rx_irq);
  }
}

void CmsdkUart::service_receive() {
  write32(base_ + kUartIntStatus, kIntRx);
  std::uint32_t state = read32(base_ + kUartState);
  if ((state & kStateRxOverrun) != 0U) {
    ++overruns_;
    write32(base_ + kUartState, kStateRxOverrun);  // write one to clear
  }
  while ((state & kStateRxFull) != 0U) {
    if (!rx_.push(static_cast<std::uint8_t>(read32(base_ + kUartData) & 0xFFU))) {
      ++overruns_;
    }
    state = read32(base_ + kUartState);
  }
}

std::size_t CmsdkUart::do_write(const std::uint8_t* data, std::size_t size) {
  std::size_t written = 0;
  while (written < size && (read32(base_ + kUartState) & kStateTxFull) == 0U) {
    write32(base_ + kUartData, data[written]);
    ++written;
  }
  return written;
}

void CmsdkUart::write_blocking(const char* text) {
  for (; *text != '\0'; ++text) {
    while ((read32(base_ + kUartState) & kStateTxFull) != 0U) {
    }
    write32(base_ + kUartData, static_cast<std::uint8_t>(*text));
  }
}

std::size_t CmsdkUart::do_read(std::uint8_t* buffer, std::size_t capacity) {
  return rx_.pop(buffer, capacity);
}

hal::Status CmsdkTimer::do_start(hal::Duration period, hal::Callback callback) {
  if (period.count_us() <= 0 || period.count_us() > 100'000'000) {
    return hal::Status::out_of_range;
  }
  callback_ = callback;
  write32(base_ + kTimerCtrl, 0U);
  write32(base_ + kTimerReload, timer_reload(period));
  write32(base_ + kTimerValue, timer_reload(period));
  write32(base_ + kTimerIntClear, 1U);
  cortex_m::nvic_set_priority(irq_, priority_);
  cortex_m::nvic_enable(irq_);
  write32(base_ + kTimerCtrl, kTimerEnable | kTimerInterrupt);
  return hal::Status::ok;
}

void CmsdkTimer::do_stop() {
  write32(base_ + kTimerCtrl, 0U);
  cortex_m::nvic_disable(irq_);
}

void CmsdkTimer::fire() {
  write32(base_ + kTimerIntClear, 1U);
  if (probe_ != nullptr) {
    probe_();
  }
  callback_();
}

void FreeRunningClock::start() {
  write32(kDualTimerBase + kDualControl, 0U);
  write32(kDualTimerBase + kDualLoad, 0xFFFFFFFFU);
  write32(kDualTimerBase + kDualControl, kDualEnable | kDual32Bit);
  last_ = read32(kDualTimerBase + kDualValue);
  elapsed_ = 0;
}

std::uint64_t FreeRunningClock::ticks() {
  // Three contexts read the clock; the extension must not be torn by a preemption.
  std::uint32_t primask = 0;
  asm volatile("mrs %0, primask" : "=r"(primask));
  cortex_m::disable_interrupts();
  const std::uint32_t value = read32(kDualTimerBase + kDualValue);
  elapsed_ += last_ - value;  // a down-counter: wraps modulo 2^32
  last_ = value;
  const std::uint64_t result = elapsed_;
  if ((primask & 1U) == 0U) {
    cortex_m::enable_interrupts();
  }
  return result;
}

hal::Instant FreeRunningClock::do_now() {
  return hal::Instant::from_boot(
      hal::Duration::microseconds(static_cast<std::int64_t>(ticks() / kTicksPerUs)));
}

hal::Status CmsdkWatchdog::do_start(hal::Duration timeout) {
  if (timeout.count_us() <= 0 || timeout.count_us() > 100'000'000) {
    return hal::Status::out_of_range;
  }
  write32(kWatchdogBase + kWdogLock, kWdogUnlockKey);
  write32(kWatchdogBase + kWdogLoad, watchdog_load(timeout));
  write32(kWatchdogBase + kWdogControl, kWdogInterruptEnable | kWdogResetEnable);
  write32(kWatchdogBase + kWdogLock, 0U);
  return hal::Status::ok;
}

void CmsdkWatchdog::do_service() {
  // Clearing the interrupt reloads the counter.
  write32(kWatchdogBase + kWdogLock, kWdogUnlockKey);
  write32(kWatchdogBase + kWdogIntClear, 1U);
  write32(kWatchdogBase + kWdogLock, 0U);
}

}  // namespace board::mps2

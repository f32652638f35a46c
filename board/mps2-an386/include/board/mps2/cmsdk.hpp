// Drivers for the ARM CMSDK peripherals of the emulated board: UART, timer, dual timer
// (as the free-running clock) and watchdog. Register offsets and bits from the Cortex-M
// System Design Kit Technical Reference Manual (ARM DDI 0479).
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/mps2/board.hpp"
#include "hal/services.hpp"
#include "hal/spsc_ring.hpp"

namespace board::mps2 {

// CMSDK UART: a one-byte receive holding register, drained by its receive interrupt
// (or by polling, on the bench link) into a ring. Transmission writes what the
// holding register takes now and never waits.
class CmsdkUart final : public hal::SerialPort {
 public:
  explicit CmsdkUart(std::uintptr_t base) : base_(base) {}
  // Baud divider, TX and RX enabled before the first write; optionally the RX interrupt.
  void start(std::uint32_t baud, unsigned rx_irq, bool rx_interrupt);
  // Moves every received byte into the ring: the receive interrupt's body.
  void service_receive();
  // Bytes dropped because the ring was full or the holding register overran.
  std::uint32_t overruns() const { return overruns_; }
  // Blocking write, for boot messages only.
  void write_blocking(const char* text);

 private:
  std::size_t do_write(const std::uint8_t* data, std::size_t size) override;
  std::size_t do_read(std::uint8_t* buffer, std::size_t capacity) override;

  std::uintptr_t base_;
  hal::SpscRing<std::uint8_t, kOperatorRxRingBytes> rx_{};
  std::uint32_t overruns_ = 0;
};

// CMSDK timer as a periodic interrupt. The board's vector table calls fire().
class CmsdkTimer final : public hal::PeriodicTimer {
 public:
  CmsdkTimer(std::uintptr_t base, unsigned irq, std::uint8_t priority)
      : base_(base), irq_(irq), priority_(priority) {}
  void fire();
  // Called at every interrupt before the callback: the timer-period test's probe.
  void set_probe(void (*probe)()) { probe_ = probe; }

 private:
  hal::Status do_start(hal::Duration period, hal::Callback callback) override;
  void do_stop() override;

  std::uintptr_t base_;
  unsigned irq_;
  std::uint8_t priority_;
  hal::Callback callback_{};
  void (*probe_)() = nullptr;
};

// The dual timer's first half, free-running down from 2^32 - 1 at the system clock,
// extended to 64 bits. It must be read at least once per wrap (171 s); the loops read
// it every 5 ms.
class FreeRunningClock final : public hal::Clock {
 public:
  void start();
  // Raw 25 MHz ticks since start, 64-bit.
  std::uint64_t ticks();

 private:
  hal::Instant do_now() override;
  std::uint32_t last_ = 0xFFFFFFFFU;
  std::uint64_t elapsed_ = 0;
};

// CMSDK watchdog: the first expiry raises the NMI (which records the reset cause), the
// second resets the board.
class CmsdkWatchdog final : public hal::Watchdog {
 private:
  hal::Status do_start(hal::Duration timeout) override;
  void do_service() override;
};

}  // namespace board::mps2

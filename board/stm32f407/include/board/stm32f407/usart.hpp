// USART2, the operator link: 115200 8N1, interrupt-driven both ways and never blocking
// (but for the boot line, write_blocking()).
// The receive interrupt moves each byte into a ring the background empties; the
// background fills a transmit ring the TXE interrupt drains.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "hal/services.hpp"
#include "hal/spsc_ring.hpp"

namespace board::stm32f407 {

using LinkRxRing = hal::SpscRing<std::uint8_t, kLinkRxRingBytes>;
using LinkTxRing = hal::SpscRing<std::uint8_t, kLinkTxRingBytes>;

class Usart final : public hal::SerialPort {
 public:
  // The rings live outside the object: all zeros, they go to .bss, while the object
  // (which has a vtable pointer) is copied from flash at start-up.
  constexpr Usart(LinkRxRing& rx, LinkTxRing& tx) : rx_(rx), tx_(tx) {}
  // Pins, clock, baud divisor (kLinkBaud, or kLinkBaudOnHsi after a clock-tree failure),
  // then receiver, transmitter and the receive interrupt. Refuses a failed setting.
  hal::Status start(hal::Result<BaudSetting> baud);
  // The USART2 vector.
  void on_interrupt();
  // Writes straight to the data register, waiting at most kLinkByteBudgetUs for room for
  // each byte (whatever the core clock: the polls are counted at 168 MHz) and stopping at
  // the first byte that finds none. Only before the first write(), whose interrupt-driven
  // bytes it would interleave with. The bytes sent.
  std::size_t write_blocking(const char* text, std::size_t size);
  // Bytes lost to a full receive ring or a receive overrun, and bytes dropped for a
  // framing error or noise.
  std::uint32_t receive_errors() const { return receive_errors_.load(std::memory_order_relaxed); }

 private:
  std::size_t do_write(const std::uint8_t* data, std::size_t size) override;
  std::size_t do_read(std::uint8_t* buffer, std::size_t capacity) override;

  LinkRxRing& rx_;
  LinkTxRing& tx_;
  std::atomic<std::uint32_t> receive_errors_{0};
  bool started_ = false;
};

}  // namespace board::stm32f407

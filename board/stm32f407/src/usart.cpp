#include "board/stm32f407/usart.hpp"

#include "board/cortex_m/core.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/wait.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::write32;
namespace usart = reg::usart;

constexpr cortex_m::Address kBase = usart::kUsart2;

}  // namespace

hal::Status Usart::start(hal::Result<BaudSetting> baud) {
  if (!baud.ok()) {
    return hal::Status::out_of_range;
  }
  configure_alternate(kLinkTxPin, kLinkAlternateFunction);
  configure_alternate(kLinkRxPin, kLinkAlternateFunction);
  cortex_m::set_bits32(reg::rcc::kApb1enr, reg::rcc::kApb1Usart2);
  static_cast<void>(read32(reg::rcc::kApb1enr));

  write32(kBase + usart::kCr1, 0U);  // 8N1, oversampling by 16; BRR only while disabled
  write32(kBase + usart::kBrr, baud.value.brr);
  write32(kBase + usart::kCr1, usart::kCr1Ue | usart::kCr1Te | usart::kCr1Re | usart::kCr1Rxneie);
  cortex_m::nvic_set_priority(kUsart2Irq, kLinkPriority);
  cortex_m::nvic_enable(kUsart2Irq);
  started_ = true;
  return hal::Status::ok;
}

void Usart::on_interrupt() {
  const std::uint32_t sr = read32(kBase + usart::kSr);
  if ((sr & (usart::kSrRxne | usart::kSrOre | usart::kSrFe | usart::kSrNf)) != 0U) {
    // Reading DR after SR clears RXNE, and ORE, FE and NF with it (RM0090 30.6.1).
    const auto byte = static_cast<std::uint8_t>(read32(kBase + usart::kDr));
    // A framing error or noise makes DR's byte a guess: dropped, and counted. An overrun
    // lost the byte after DR's, which is itself good: counted, and DR's byte kept.
    const bool garbled = (sr & (usart::kSrFe | usart::kSrNf)) != 0U;
    if (garbled || (sr & usart::kSrOre) != 0U) {
      receive_errors_.fetch_add(1U, std::memory_order_relaxed);
    }
    if (!garbled && (sr & usart::kSrRxne) != 0U && !rx_.push(byte)) {
      receive_errors_.fetch_add(1U, std::memory_order_relaxed);
    }
  }
  const std::uint32_t cr1 = read32(kBase + usart::kCr1);
  if ((cr1 & usart::kCr1Txeie) != 0U && (sr & usart::kSrTxe) != 0U) {
    std::uint8_t b = 0;
    if (tx_.pop(b)) {
      write32(kBase + usart::kDr, b);
    } else {
      // Nothing left: mute TXE until the background queues more. The background only
      // ever sets this bit, after its bytes are in the ring, so none is stranded.
      write32(kBase + usart::kCr1, cr1 & ~usart::kCr1Txeie);
    }
  }
}

std::size_t Usart::do_write(const std::uint8_t* data, std::size_t size) {
  if (!started_) {
    return 0;
  }
  const std::size_t queued = tx_.push(data, size);
  if (queued > 0U) {
    // A read-modify-write against the interrupt, which may clear TXEIE in between: then
    // this write sets it again and the interrupt finds the new bytes. Either way TXEIE
    // ends up set with bytes in the ring.
    cortex_m::set_bits32(kBase + usart::kCr1, usart::kCr1Txeie);
  }
  return queued;
}

std::size_t Usart::write_blocking(const char* text, std::size_t size) {
  if (!started_) {
    return 0;
  }
  const std::uint32_t polls = polls_for(kLinkByteBudgetUs, kSysclkHz);
  std::size_t sent = 0;
  while (sent < size && wait_for(kBase + usart::kSr, usart::kSrTxe, usart::kSrTxe, polls)) {
    write32(kBase + usart::kDr, static_cast<std::uint8_t>(text[sent]));
    ++sent;
  }
  return sent;
}

std::size_t Usart::do_read(std::uint8_t* buffer, std::size_t capacity) {
  return rx_.pop(buffer, capacity);
}

}  // namespace board::stm32f407

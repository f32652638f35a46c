#include "board/stm32f407/gpio.hpp"

namespace board::stm32f407 {
namespace {

using cortex_m::read32;
using cortex_m::with_field;
using cortex_m::write32;

// Two-bit fields (MODER, OSPEEDR, PUPDR) for one pin. Each port is configured from the
// main line before the interrupts that use it are enabled, so a read-modify-write here
// races with nothing.
void set_field2(Pin pin, cortex_m::Address offset, std::uint32_t value) {
  const cortex_m::Address address = port_base(pin.port) + offset;
  write32(address, with_field(read32(address), 2U * pin.number, 2U, value));
}

}  // namespace

void enable_port_clock(Port port) {
  cortex_m::set_bits32(reg::rcc::kAhb1enr, reg::bit(static_cast<unsigned>(port)));
  // RM0090 7.3.10: the clock reaches the peripheral a couple of cycles after the write;
  // reading the register back is the documented wait.
  static_cast<void>(read32(reg::rcc::kAhb1enr));
}

void configure_analog(Pin pin) {
  enable_port_clock(pin.port);
  set_field2(pin, reg::gpio::kPupdr, 0U);  // no pull: it would load the signal
  set_field2(pin, reg::gpio::kModer, reg::gpio::kModeAnalog);
}

void configure_alternate(Pin pin, std::uint32_t function) {
  enable_port_clock(pin.port);
  const cortex_m::Address afr =
      port_base(pin.port) + (pin.number < 8U ? reg::gpio::kAfrl : reg::gpio::kAfrh);
  write32(afr, with_field(read32(afr), 4U * (pin.number % 8U), 4U, function));
  set_field2(pin, reg::gpio::kOspeedr, reg::gpio::kSpeedMedium);
  set_field2(pin, reg::gpio::kPupdr, reg::gpio::kPullUp);  // an idle line is high
  set_field2(pin, reg::gpio::kModer, reg::gpio::kModeAlternate);
}

void GpioOutput::configure(hal::State initial) {
  enable_port_clock(pin_.port);
  configured_ = true;
  do_set_state(initial);  // the latch first, then the direction
  const cortex_m::Address otyper = port_base(pin_.port) + reg::gpio::kOtyper;
  write32(otyper, read32(otyper) & ~reg::bit(pin_.number));  // push-pull
  set_field2(pin_, reg::gpio::kOspeedr, reg::gpio::kSpeedLow);
  set_field2(pin_, reg::gpio::kPupdr, 0U);
  set_field2(pin_, reg::gpio::kModer, reg::gpio::kModeOutput);
}

hal::Status GpioOutput::do_set_state(hal::State state) {
  if (!configured_) {
    return hal::Status::unavailable;
  }
  // BSRR sets or resets one pin in a single write: no read-modify-write, so the 5 ms
  // and 40 ms contexts can drive pins of the same port without a lock.
  const bool high = hal::to_level(state, pin_.polarity) == hal::Level::high;
  write32(port_base(pin_.port) + reg::gpio::kBsrr, reg::bit(pin_.number + (high ? 0U : 16U)));
  return hal::Status::ok;
}

void GpioInput::configure() {
  enable_port_clock(pin_.port);
  set_field2(pin_, reg::gpio::kPupdr, reg::gpio::kPullDown);
  set_field2(pin_, reg::gpio::kModer, reg::gpio::kModeInput);
  configured_ = true;
}

hal::Result<hal::State> GpioInput::do_state() {
  if (!configured_) {
    // What a dead opto stage reads (low, through the pull-down): tripped for a safety
    // contact, not ready for a status input.
    return {hal::to_state(hal::Level::low, pin_.polarity), hal::Status::unavailable};
  }
  const bool high = (read32(port_base(pin_.port) + reg::gpio::kIdr) & reg::bit(pin_.number)) != 0U;
  return {hal::to_state(high ? hal::Level::high : hal::Level::low, pin_.polarity), hal::Status::ok};
}

}  // namespace board::stm32f407

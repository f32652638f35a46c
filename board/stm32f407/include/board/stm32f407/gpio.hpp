// GPIO for the opto-isolated outputs and inputs, and the pin set-up the other drivers
// share (analog and alternate-function pins). The logical state goes through the pin's
// polarity from board.hpp (hal::to_level / hal::to_state).
#pragma once

#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/registers.hpp"
#include "hal/digital.hpp"

namespace board::stm32f407 {

constexpr cortex_m::Address port_base(Port port) {
  return reg::gpio::kPortA + reg::gpio::kPortStride * static_cast<std::uint32_t>(port);
}

// Turns on the port's AHB1 clock (idempotent).
void enable_port_clock(Port port);
void configure_analog(Pin pin);
void configure_alternate(Pin pin, std::uint32_t function);

class GpioOutput final : public hal::DigitalOutput {
 public:
  explicit constexpr GpioOutput(Pin pin) : pin_(pin) {}
  // Sets the output latch to `initial` before the pin becomes an output, so the pin never
  // shows another level on the way out of its floating reset state. Push-pull, low speed:
  // an opto LED needs no edge rate, and slow edges radiate less.
  void configure(hal::State initial);

 private:
  hal::Status do_set_state(hal::State state) override;

  Pin pin_;
  bool configured_ = false;
};

class GpioInput final : public hal::DigitalInput {
 public:
  explicit constexpr GpioInput(Pin pin) : pin_(pin) {}
  // Input with the pull-down on: an unpowered opto stage reads low.
  void configure();

 private:
  hal::Result<hal::State> do_state() override;

  Pin pin_;
  bool configured_ = false;
};

}  // namespace board::stm32f407

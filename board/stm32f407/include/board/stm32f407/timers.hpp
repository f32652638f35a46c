// The loop timers and the microsecond clock.
//  - LoopTimer: TIM2 at 1 MHz, the 5 ms speed loop. Its channel 1 in PWM mode 2 puts a
//    rising edge on TRGO kAdcLeadUs before each overflow, which starts the ADC's
//    injected conversions, so every tick reads a sample taken just before it.
//  - PendedTimer: the 40 ms load loop, a lower-priority interrupt (TIM7's vector, with
//    TIM7 itself never clocked) that the 5 ms interrupt pends on every 8th tick, after
//    its own work. The two loops cannot drift apart, and when both fall due the 5 ms
//    tick runs first, as the firmware assumes.
//  - MicrosecondClock: TIM5, 32-bit at 1 MHz, extended to 64 bits by its wrap interrupt.
#pragma once

#include <atomic>
#include <cstdint>

#include "board/stm32f407/board.hpp"
#include "hal/services.hpp"

namespace board::stm32f407 {

class PendedTimer final : public hal::PeriodicTimer {
 public:
  // The TIM7 vector: runs the callback.
  void on_interrupt() const { callback_(); }
  // From the base timer's interrupt, after its callback: `base_ticks` counted since the
  // base started, with `base_period` each.
  void on_base_tick(std::uint32_t base_ticks, hal::Duration base_period) const;

 private:
  // Periods must be whole multiples (1..255) of the speed loop's period.
  hal::Status do_start(hal::Duration period, hal::Callback callback) override;
  void do_stop() override;

  hal::Callback callback_{};
  std::uint32_t divider_ = 0;
  std::atomic<bool> running_{false};
};

class LoopTimer final : public hal::PeriodicTimer {
 public:
  explicit constexpr LoopTimer(PendedTimer& follower) : follower_(follower) {}
  // The TIM2 vector.
  void on_interrupt();

 private:
  hal::Status do_start(hal::Duration period, hal::Callback callback) override;
  void do_stop() override;

  PendedTimer& follower_;
  hal::Callback callback_{};
  hal::Duration period_{};
  std::uint32_t ticks_ = 0;  // written by the TIM2 interrupt only
};

class MicrosecondClock final : public hal::Clock {
 public:
  void start();
  // The TIM5 vector: one more wrap of the 32-bit counter.
  void on_interrupt();

 private:
  hal::Instant do_now() override;

  std::atomic<std::uint32_t> wraps_{0};
  bool started_ = false;
};

}  // namespace board::stm32f407

// The processor-in-the-loop services: in lockstep the bench is the clock. The timers
// are the timer-driven build's interrupt vectors and priorities, pended by the frame
// loop instead of counted down by the hardware; the clock and the watchdog count bench
// time; the operator link's bytes ride in the frames.
#pragma once

#include <cstdint>

#include "board/mps2/cmsdk.hpp"
#include "hal/services.hpp"
#include "hal/spsc_ring.hpp"

namespace board::mps2 {

class LockstepTimer final : public hal::PeriodicTimer {
 public:
  LockstepTimer(unsigned irq, std::uint8_t priority) : irq_(irq), priority_(priority) {}
  // Pends the interrupt; it runs before trigger() returns, since it outranks thread mode.
  void trigger();
  // The interrupt's body: the firmware's callback, costed in SysTick counts.
  void fire();
  bool running() const { return running_; }
  std::uint32_t last_cost() const { return last_cost_; }
  std::uint32_t fires() const { return fires_; }

 private:
  hal::Status do_start(hal::Duration period, hal::Callback callback) override;
  void do_stop() override;

  unsigned irq_;
  std::uint8_t priority_;
  hal::Callback callback_{};
  bool running_ = false;
  std::uint32_t last_cost_ = 0;
  std::uint32_t fires_ = 0;
};

class LockstepClock final : public hal::Clock {
 public:
  void set(hal::Instant now) { now_ = now; }

 private:
  hal::Instant do_now() override { return now_; }
  hal::Instant now_{};
};

// Expires when bench time passes the timeout without a service; the frame loop then
// records the cause and resets the board.
class LockstepWatchdog final : public hal::Watchdog {
 public:
  explicit LockstepWatchdog(hal::Clock& clock) : clock_(clock) {}
  bool expired();

 private:
  hal::Status do_start(hal::Duration timeout) override;
  void do_service() override { last_service_ = clock_.now(); }

  hal::Clock& clock_;
  bool started_ = false;
  hal::Duration timeout_{};
  hal::Instant last_service_{};
};

// The operator link inside the frames: what a tick frame brings is read by the
// firmware; what it writes leaves in the answer, at most a tick's worth of 115 200 baud.
class FrameSerial final : public hal::SerialPort {
 public:
  void receive(const std::uint8_t* data, std::size_t size);
  std::size_t take(std::uint8_t* out, std::size_t capacity);
  std::uint32_t dropped() const { return dropped_; }

 private:
  std::size_t do_write(const std::uint8_t* data, std::size_t size) override;
  std::size_t do_read(std::uint8_t* buffer, std::size_t capacity) override;

  hal::SpscRing<std::uint8_t, kOperatorRxRingBytes> rx_{};
  hal::SpscRing<std::uint8_t, kOperatorTxRingBytes> tx_{};
  std::uint32_t dropped_ = 0;
};

}  // namespace board::mps2

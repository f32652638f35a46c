// The simulated board's services: a clock that only moves when the board advances,
// timers fired by it, a serial port made of two byte queues, and a watchdog that
// reports a missed service.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "board/sim/board.hpp"
#include "hal/services.hpp"
#include "hal/spsc_ring.hpp"

namespace board::sim {

class SimClock final : public hal::Clock {
 public:
  void advance(hal::Duration d) { now_ = now_ + d; }
  hal::Instant current() const { return now_; }
  // Called at every read by the firmware, before the time is taken: the one place a test
  // can make time pass inside a handler, and so act out an interrupt that preempts it.
  void on_read(std::function<void()> hook) { hook_ = std::move(hook); }

 private:
  hal::Instant do_now() override {
    if (hook_) {
      hook_();
    }
    return now_;
  }
  hal::Instant now_{};
  std::function<void()> hook_;
};

class SimTimer final : public hal::PeriodicTimer {
 public:
  SimTimer(int priority, const SimClock& clock) : priority_(priority), clock_(clock) {}

  int priority() const { return priority_; }
  bool running() const { return running_; }
  hal::Duration period() const { return period_; }
  bool due() const { return running_ && clock_.current() >= next_; }
  // Runs the handler as its interrupt would. A test may also call it from inside
  // another handler to act out a preemption.
  void fire() {
    next_ = next_ + period_;
    ++fired_;
    ++depth_;
    callback_();
    --depth_;
  }
  std::uint64_t fired() const { return fired_; }
  // After the CPU stood still until `now`: the periods it missed collapse into one
  // pending interrupt, as a hardware timer's flag does, and the phase is kept.
  void collapse_missed(hal::Instant now) {
    if (running_ && next_ <= now) {
      next_ = next_ + period_ * ((now - next_) / period_);
    }
  }
  bool in_handler() const { return depth_ > 0; }

 private:
  hal::Status do_start(hal::Duration period, hal::Callback callback) override {
    if (period <= hal::Duration{} || period % kPlantStep != hal::Duration{}) {
      return hal::Status::out_of_range;
    }
    period_ = period;
    callback_ = callback;
    next_ = clock_.current() + period;
    running_ = true;
    return hal::Status::ok;
  }
  void do_stop() override { running_ = false; }

  int priority_;
  const SimClock& clock_;
  hal::Duration period_{};
  hal::Callback callback_{};
  hal::Instant next_{};
  bool running_ = false;
  std::uint64_t fired_ = 0;
  int depth_ = 0;
};

// The operator link. The test (or the bench) is the other end of the cable.
class SimSerialPort final : public hal::SerialPort {
 public:
  // Host to firmware; returns how many bytes fitted.
  std::size_t inject(const std::vector<std::uint8_t>& bytes);
  // Firmware to host: everything written since the last call.
  std::vector<std::uint8_t> take_output();
  std::uint64_t overflowed_bytes() const { return overflowed_; }

 private:
  std::size_t do_write(const std::uint8_t* data, std::size_t size) override;
  std::size_t do_read(std::uint8_t* buffer, std::size_t capacity) override {
    return to_firmware_.pop(buffer, capacity);
  }

  hal::SpscRing<std::uint8_t, kSerialQueueBytes> to_firmware_;
  hal::SpscRing<std::uint8_t, kSerialQueueBytes> from_firmware_;
  std::uint64_t overflowed_ = 0;
};

class SimWatchdog final : public hal::Watchdog {
 public:
  explicit SimWatchdog(const SimClock& clock) : clock_(clock) {}

  // Called by the board as time passes; a service late by any amount is a miss.
  void check();
  bool started() const { return started_; }
  std::uint32_t missed_services() const { return missed_; }
  hal::Instant first_miss() const { return first_miss_; }

 private:
  hal::Status do_start(hal::Duration timeout) override;
  void do_service() override;

  const SimClock& clock_;
  hal::Duration timeout_{};
  hal::Instant last_service_{};
  hal::Instant first_miss_{};
  bool started_ = false;
  bool expired_ = false;  // one miss is counted once, until the next service
  std::uint32_t missed_ = 0;
};

}  // namespace board::sim

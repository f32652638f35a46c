#include "board/mps2/lockstep.hpp"

#include "board/cortex_m/core.hpp"

namespace board::mps2 {

hal::Status LockstepTimer::do_start(hal::Duration period, hal::Callback callback) {
  if (period.count_us() <= 0) {
    return hal::Status::out_of_range;
  }
  callback_ = callback;
  cortex_m::nvic_set_priority(irq_, priority_);
  cortex_m::nvic_enable(irq_);
  running_ = true;
  return hal::Status::ok;
}

void LockstepTimer::do_stop() {
  running_ = false;
  cortex_m::nvic_disable(irq_);
}

void LockstepTimer::trigger() {
  if (!running_) {
    return;
  }
  cortex_m::nvic_set_pending(irq_);
  asm volatile("dsb\n\tisb" ::: "memory");
}

void LockstepTimer::fire() {
  const std::uint32_t before = cortex_m::systick_now();
  callback_();
  last_cost_ = cortex_m::systick_elapsed(before, cortex_m::systick_now());
  ++fires_;
}

hal::Status LockstepWatchdog::do_start(hal::Duration timeout) {
  if (timeout.count_us() <= 0) {
    return hal::Status::out_of_range;
  }
  timeout_ = timeout;
  last_service_ = clock_.now();
  started_ = true;
  return hal::Status::ok;
}

bool LockstepWatchdog::expired() {
  return started_ && clock_.now() - last_service_ > timeout_;
}

void FrameSerial::receive(const std::uint8_t* data, std::size_t size) {
  dropped_ += static_cast<std::uint32_t>(size - rx_.push(data, size));
}

std::size_t FrameSerial::take(std::uint8_t* out, std::size_t capacity) {
  return tx_.pop(out, capacity);
}

std::size_t FrameSerial::do_write(const std::uint8_t* data, std::size_t size) {
  return tx_.push(data, size);
}

std::size_t FrameSerial::do_read(std::uint8_t* buffer, std::size_t capacity) {
  return rx_.pop(buffer, capacity);
}

}  // namespace board::mps2

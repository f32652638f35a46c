// A single-producer single-consumer byte ring, for a UART's receive interrupt and the
// main loop (or the other way round for transmission): each index has one writer
// context, and the acquire and release pair makes a byte visible before its index.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace board::cortex_m {

template <std::size_t N>
class ByteRing {
  static_assert(N != 0U && (N & (N - 1U)) == 0U, "a power of two, so the indices wrap by masking");

 public:
  bool push(std::uint8_t b) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= N) {
      return false;
    }
    bytes_[head & (N - 1U)] = b;
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }
  bool pop(std::uint8_t& b) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) {
      return false;
    }
    b = bytes_[tail & (N - 1U)];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  std::uint8_t bytes_[N] = {};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
};

}  // namespace board::cortex_m

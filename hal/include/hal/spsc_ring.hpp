// A single-producer, single-consumer ring of fixed capacity: the one ring of the project.
// The UART drivers (interrupt and main loop), the firmware's hand-over queues (between
// its interrupt contexts) and the simulated serial port all use it.
//
// Safe whichever side has the higher priority, on one core or two: each index is
// written by one side only, and the release store of an index after the item, paired
// with the other side's acquire load, makes the item visible before its index. The
// indices run freely and wrap at 2^32; the capacity, a power of two, divides that, so
// head - tail is the fill level even across the wrap.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace hal {

template <typename T, std::size_t kCapacity>
class SpscRing {
  static_assert(kCapacity != 0U && (kCapacity & (kCapacity - 1U)) == 0U,
                "a power of two, so the free-running indices wrap by masking");
  static_assert(kCapacity <= (std::size_t{1} << 31U), "the fill level fits the 32-bit indices");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free,
                "the indices must be lock-free to be shared with an interrupt");

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  // Producer side. False, and nothing written, when full.
  bool push(const T& value) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kCapacity) {
      return false;
    }
    items_[head & kMask] = value;
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }
  // As many of `values` as fit, in order; returns how many.
  std::size_t push(const T* values, std::size_t count) {
    std::size_t pushed = 0;
    while (pushed < count && push(values[pushed])) {
      ++pushed;
    }
    return pushed;
  }

  // Consumer side. False, and `out` untouched, when empty.
  bool pop(T& out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) {
      return false;
    }
    out = items_[tail & kMask];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }
  // Up to `capacity` items, oldest first; returns how many.
  std::size_t pop(T* out, std::size_t capacity) {
    std::size_t popped = 0;
    while (popped < capacity && pop(out[popped])) {
      ++popped;
    }
    return popped;
  }

  // Either side: a snapshot, exact for the side that asks about its own work.
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  bool empty() const { return size() == 0U; }

 private:
  static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(kCapacity - 1U);

  T items_[kCapacity] = {};
  std::atomic<std::uint32_t> head_{0};  // written by the producer only
  std::atomic<std::uint32_t> tail_{0};  // written by the consumer only
};

}  // namespace hal

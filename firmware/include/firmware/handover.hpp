// Race-free hand-over between the firmware's three contexts on one core:
//   5 ms tick (highest priority) > 40 ms tick > background (main loop).
// A higher context can interrupt a lower one at any instruction, never the other way
// round, and nothing runs truly in parallel. Each primitive has exactly one writer
// context and one reader context; docs/firmware.md says which is used where.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "hal/spsc_ring.hpp"

namespace firmware {

// Writer of LOWER priority than the reader (40 ms -> 5 ms, background -> 40 ms).
// The writer fills the slot that is not published, then publishes it with one atomic
// store. The reader cannot be interrupted by the writer, so whatever slot it copies is
// never written during the copy.
template <typename T>
class DoubleBuffer {
 public:
  void publish(const T& value) {
    const std::uint32_t next = 1U - published_.load(std::memory_order_relaxed);
    slots_[next] = value;
    std::atomic_signal_fence(std::memory_order_release);
    published_.store(next, std::memory_order_release);
    sequence_.fetch_add(1U, std::memory_order_release);
  }
  T read() const {
    const std::uint32_t index = published_.load(std::memory_order_acquire);
    std::atomic_signal_fence(std::memory_order_acquire);
    return slots_[index];
  }
  // The published slot itself, for a reader that copies parts of a large record (the
  // configuration) without a whole copy first. Safe for the same reason as read(): the
  // writer cannot run until the reader's context has finished with it.
  const T& view() const {
    const std::uint32_t index = published_.load(std::memory_order_acquire);
    std::atomic_signal_fence(std::memory_order_acquire);
    return slots_[index];
  }
  std::uint32_t sequence() const { return sequence_.load(std::memory_order_acquire); }

 private:
  T slots_[2] = {};
  std::atomic<std::uint32_t> published_{0};
  std::atomic<std::uint32_t> sequence_{0};
};

// Writer of HIGHER priority than the reader (5 ms -> 40 ms). A sequence lock: the
// writer makes the sequence odd, writes, makes it even; the reader copies between two
// reads of the sequence and retries if the writer ran in between. The writer runs at
// most once per 5 ms and a copy takes microseconds, so one retry is the most that can
// happen; more is reported as a failure (an overrun) instead of looping.
template <typename T>
class SeqLock {
 public:
  static constexpr int kMaxAttempts = 4;

  void write(const T& value) {
    sequence_.fetch_add(1U, std::memory_order_relaxed);  // odd: writing
    std::atomic_signal_fence(std::memory_order_seq_cst);
    value_ = value;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    sequence_.fetch_add(1U, std::memory_order_release);  // even: done
  }

  // `during_copy` is called between the two halves of the copy: tests use it to act out
  // the writer preempting the reader at the worst moment. It is a no-op otherwise.
  template <typename Hook>
  bool read(T& out, std::uint32_t& sequence, Hook&& during_copy) const {
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      const std::uint32_t before = sequence_.load(std::memory_order_acquire);
      std::atomic_signal_fence(std::memory_order_seq_cst);
      out = value_;
      during_copy();
      std::atomic_signal_fence(std::memory_order_seq_cst);
      const std::uint32_t after = sequence_.load(std::memory_order_acquire);
      if (before == after && (before & 1U) == 0U) {
        sequence = before;
        return true;
      }
    }
    return false;
  }
  bool read(T& out, std::uint32_t& sequence) const {
    return read(out, sequence, [] {});
  }

 private:
  T value_ = {};
  std::atomic<std::uint32_t> sequence_{0};
};

// Records from one context to another, in order: the project's one ring
// (hal/spsc_ring.hpp), safe whichever side has the higher priority, with a count of the
// records that found it full. A producer never waits for its consumer.
template <typename T, std::size_t kCapacity>
class SpscQueue {
 public:
  bool push(const T& value) {
    if (ring_.push(value)) {
      return true;
    }
    dropped_.fetch_add(1U, std::memory_order_relaxed);
    return false;
  }
  bool pop(T& out) { return ring_.pop(out); }
  std::uint32_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  bool empty() const { return ring_.empty(); }

 private:
  hal::SpscRing<T, kCapacity> ring_;
  std::atomic<std::uint32_t> dropped_{0};
};

}  // namespace firmware

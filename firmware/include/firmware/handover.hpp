// Race-free hand-over between the firmware's three contexts on one core:
//   5 ms tick (highest priority) > 40 ms tick > background (main loop).
// A higher context can interrupt a lower one at any instruction, never the other way
// round, and nothing runs truly in parallel. Each primitive has exactly one writer
// context, and readers of higher or of lower priority as the primitive allows; the
// compiler keeps it so: the operations are private, reached only through the
// primitive's writer end or its reader end, and each context is handed only the ends it
// uses (mailboxes.hpp). docs/firmware.md tabulates who writes and who reads what.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "hal/spsc_ring.hpp"

namespace firmware {

// Writer of LOWER priority than the reader (40 ms -> 5 ms, background -> the loops).
// The writer fills the slot that is not published, then publishes it with one atomic
// store. The reader cannot be interrupted by the writer, so whatever slot it copies is
// never written during the copy.
template <typename T>
class DoubleBuffer {
 public:
  class Writer {
   public:
    explicit Writer(DoubleBuffer& box) : box_(&box) {}
    void publish(const T& value) { box_->publish(value); }

   private:
    DoubleBuffer* box_;
  };

  class Reader {
   public:
    explicit Reader(const DoubleBuffer& box) : box_(&box) {}
    T read() const { return box_->slots_[box_->published()]; }
    // The published slot itself, for a reader that copies parts of a large record (the
    // configuration) without a whole copy first. Safe for the same reason as read(): the
    // writer cannot run until the reader's context has finished with it.
    const T& view() const { return box_->slots_[box_->published()]; }
    std::uint32_t sequence() const { return box_->sequence_.load(std::memory_order_acquire); }
    // True once per publication: whether one came since `seen`, which it then updates.
    bool fresh(std::uint32_t& seen) const {
      const std::uint32_t now = sequence();
      if (now == seen) {
        return false;
      }
      seen = now;
      return true;
    }

   private:
    const DoubleBuffer* box_;
  };

  Writer writer() { return Writer(*this); }
  Reader reader() const { return Reader(*this); }

 private:
  void publish(const T& value) {
    const std::uint32_t next = 1U - published_.load(std::memory_order_relaxed);
    slots_[next] = value;
    std::atomic_signal_fence(std::memory_order_release);
    published_.store(next, std::memory_order_release);
    sequence_.fetch_add(1U, std::memory_order_release);
  }
  std::uint32_t published() const {
    const std::uint32_t index = published_.load(std::memory_order_acquire);
    std::atomic_signal_fence(std::memory_order_acquire);
    return index;
  }

  T slots_[2] = {};
  std::atomic<std::uint32_t> published_{0};
  std::atomic<std::uint32_t> sequence_{0};
};

// Writer of HIGHER priority than the reader (5 ms -> 40 ms and background). A sequence
// lock: the writer makes the sequence odd, writes, makes it even; the reader copies
// between two reads of the sequence and retries if the writer ran in between. The
// writer runs at most once per 5 ms and a copy takes microseconds, so one retry is the
// most that can happen; more is reported as a failure (an overrun) instead of looping.
template <typename T>
class SeqLock {
 public:
  static constexpr int kMaxAttempts = 4;

  class Writer {
   public:
    explicit Writer(SeqLock& lock) : lock_(&lock) {}
    void write(const T& value) { lock_->write(value); }

   private:
    SeqLock* lock_;
  };

  class Reader {
   public:
    explicit Reader(const SeqLock& lock) : lock_(&lock) {}
    // `during_copy` is called between the two halves of the copy: tests use it to act
    // out the writer preempting the reader at the worst moment.
    template <typename Hook>
    bool read(T& out, std::uint32_t& sequence, Hook&& during_copy) const {
      return lock_->read(out, sequence, during_copy);
    }
    bool read(T& out, std::uint32_t& sequence) const {
      return lock_->read(out, sequence, [] {});
    }

   private:
    const SeqLock* lock_;
  };

  Writer writer() { return Writer(*this); }
  Reader reader() const { return Reader(*this); }

 private:
  void write(const T& value) {
    sequence_.fetch_add(1U, std::memory_order_relaxed);  // odd: writing
    std::atomic_signal_fence(std::memory_order_seq_cst);
    value_ = value;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    sequence_.fetch_add(1U, std::memory_order_release);  // even: done
  }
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

  T value_ = {};
  std::atomic<std::uint32_t> sequence_{0};
};

// Records from one context to another, in order: the project's one ring
// (hal/spsc_ring.hpp), safe whichever side has the higher priority, with a count of the
// records that found it full. A producer never waits for its consumer.
template <typename T, std::size_t kCapacity>
class Queue {
 public:
  class Producer {
   public:
    explicit Producer(Queue& queue) : queue_(&queue) {}
    // False, and the record dropped and counted, when the queue is full.
    bool push(const T& value) { return queue_->push(value); }

   private:
    Queue* queue_;
  };

  class Consumer {
   public:
    explicit Consumer(Queue& queue) : queue_(&queue) {}
    bool pop(T& out) { return queue_->ring_.pop(out); }
    bool empty() const { return queue_->ring_.empty(); }
    std::uint32_t dropped() const { return queue_->dropped_.load(std::memory_order_relaxed); }

   private:
    Queue* queue_;
  };

  Producer producer() { return Producer(*this); }
  Consumer consumer() { return Consumer(*this); }

 private:
  bool push(const T& value) {
    if (ring_.push(value)) {
      return true;
    }
    dropped_.fetch_add(1U, std::memory_order_relaxed);
    return false;
  }

  hal::SpscRing<T, kCapacity> ring_;
  std::atomic<std::uint32_t> dropped_{0};
};

// One word from a lower context to a higher one, or the other way: the latest value
// wins, and a read sees either the old word or the new one, never a mixture.
template <typename T>
class Signal {
  static_assert(std::atomic<T>::is_always_lock_free,
                "lock-free on the Cortex-M4 (no 64-bit atomics there)");

 public:
  class Writer {
   public:
    explicit Writer(Signal& signal) : signal_(&signal) {}
    void store(T value) { signal_->value_.store(value, std::memory_order_release); }
    // For a counter (the parameter saves): one more, returned.
    T increment() { return signal_->value_.fetch_add(T{1}, std::memory_order_acq_rel) + T{1}; }

   private:
    Signal* signal_;
  };

  class Reader {
   public:
    explicit Reader(const Signal& signal) : signal_(&signal) {}
    T load() const { return signal_->value_.load(std::memory_order_acquire); }

   private:
    const Signal* signal_;
  };

  Writer writer() { return Writer(*this); }
  Reader reader() const { return Reader(*this); }

 private:
  std::atomic<T> value_{};
};

}  // namespace firmware

// A fixed-capacity, time-stamped record of everything the firmware drives: each output
// pin change and each DAC write, in the order they happened.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/analog.hpp"
#include "hal/digital.hpp"
#include "hal/time.hpp"

namespace board::sim {

enum class Output : std::uint8_t {
  drive_forward,
  drive_reverse,
  computer_select,
  alarm,
  drive_reference
};

struct OutputEvent {
  hal::Instant at;
  Output output;
  hal::Level level;    // pins
  hal::Counts counts;  // DAC
};

template <std::size_t kCapacity>
class EventLog {
 public:
  // When full, the oldest events give way and dropped() counts them.
  void record(const OutputEvent& event) {
    events_[(first_ + size_) % kCapacity] = event;
    if (size_ < kCapacity) {
      ++size_;
    } else {
      first_ = (first_ + 1) % kCapacity;
      ++dropped_;
    }
  }
  std::size_t size() const { return size_; }
  const OutputEvent& operator[](std::size_t i) const { return events_[(first_ + i) % kCapacity]; }
  std::uint64_t dropped() const { return dropped_; }
  void clear() {
    first_ = 0;
    size_ = 0;
    dropped_ = 0;
  }

 private:
  std::array<OutputEvent, kCapacity> events_{};
  std::size_t first_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

// 4096 events (64 KiB): the last 20 s of DAC writes at 5 ms, with every pin change;
// older events are dropped and counted. At 1 MiB every bench run zeroed and faulted in
// 256 pages it never used.
inline constexpr std::size_t kEventLogCapacity = 1U << 12U;
using OutputEventLog = EventLog<kEventLogCapacity>;

}  // namespace board::sim

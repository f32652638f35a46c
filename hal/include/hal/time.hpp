// Time for the firmware and the HAL: a signed count of microseconds, which spans
// +-292 000 years and is exact for the 5 ms and 40 ms periods. <chrono> is not a
// freestanding header, so this is the project's own small duration type.
#pragma once

#include <compare>
#include <cstdint>

namespace hal {

class Duration {
 public:
  constexpr Duration() = default;
  static constexpr Duration microseconds(std::int64_t us) { return Duration(us); }
  static constexpr Duration milliseconds(std::int64_t ms) { return Duration(ms * 1000); }
  static constexpr Duration seconds(std::int64_t s) { return Duration(s * 1000000); }

  constexpr std::int64_t count_us() const { return us_; }
  // For the control code, which takes its periods as numbers of seconds.
  constexpr float as_seconds() const { return static_cast<float>(us_) * 1e-6F; }

  constexpr Duration operator+(Duration other) const { return Duration(us_ + other.us_); }
  constexpr Duration operator-(Duration other) const { return Duration(us_ - other.us_); }
  constexpr Duration operator*(std::int64_t n) const { return Duration(us_ * n); }
  constexpr std::int64_t operator/(Duration other) const { return us_ / other.us_; }
  constexpr Duration operator%(Duration other) const { return Duration(us_ % other.us_); }
  constexpr Duration& operator+=(Duration other) {
    us_ += other.us_;
    return *this;
  }
  constexpr auto operator<=>(const Duration&) const = default;

 private:
  explicit constexpr Duration(std::int64_t us) : us_(us) {}
  std::int64_t us_ = 0;
};

constexpr Duration operator*(std::int64_t n, Duration d) {
  return d * n;
}

// A point on the monotonic clock, as the time since boot.
class Instant {
 public:
  constexpr Instant() = default;
  static constexpr Instant from_boot(Duration since_boot) { return Instant(since_boot); }
  constexpr Duration since_boot() const { return since_boot_; }

  constexpr Instant operator+(Duration d) const { return Instant(since_boot_ + d); }
  constexpr Duration operator-(Instant other) const { return since_boot_ - other.since_boot_; }
  constexpr auto operator<=>(const Instant&) const = default;

 private:
  explicit constexpr Instant(Duration d) : since_boot_(d) {}
  Duration since_boot_{};
};

}  // namespace hal

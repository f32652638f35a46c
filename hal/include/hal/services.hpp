// The services the loops run on: a monotonic clock, periodic timers, a serial port and a
// watchdog. One small interface each.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/status.hpp"
#include "hal/time.hpp"

namespace hal {

class Clock {
 public:
  Instant now() { return do_now(); }

 protected:
  Clock() = default;
  ~Clock() = default;

 private:
  virtual Instant do_now() = 0;
};

// What a timer calls: a plain function and its context, since the target has no heap
// for a closure.
struct Callback {
  void (*function)(void* context) = nullptr;
  void* context = nullptr;

  void operator()() const {
    if (function != nullptr) {
      function(context);
    }
  }
};

// A periodic interrupt. The board fixes each timer's priority: the 5 ms timer preempts
// the 40 ms one, never the other way round.
class PeriodicTimer {
 public:
  Status start(Duration period, Callback callback) { return do_start(period, callback); }
  void stop() { do_stop(); }

 protected:
  PeriodicTimer() = default;
  ~PeriodicTimer() = default;

 private:
  virtual Status do_start(Duration period, Callback callback) = 0;
  virtual void do_stop() = 0;
};

// Non-blocking byte I/O: each call moves what it can and says how much.
class SerialPort {
 public:
  std::size_t write(const std::uint8_t* data, std::size_t size) { return do_write(data, size); }
  std::size_t read(std::uint8_t* buffer, std::size_t capacity) { return do_read(buffer, capacity); }

 protected:
  SerialPort() = default;
  ~SerialPort() = default;

 private:
  virtual std::size_t do_write(const std::uint8_t* data, std::size_t size) = 0;
  virtual std::size_t do_read(std::uint8_t* buffer, std::size_t capacity) = 0;
};

// Once started it cannot be stopped; a missed service resets the controller.
class Watchdog {
 public:
  Status start(Duration timeout) { return do_start(timeout); }
  void service() { do_service(); }

 protected:
  Watchdog() = default;
  ~Watchdog() = default;

 private:
  virtual Status do_start(Duration timeout) = 0;
  virtual void do_service() = 0;
};

}  // namespace hal

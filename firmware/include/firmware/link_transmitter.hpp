// The operator link's transmit side: whole lines into a fixed buffer, which the port
// drains as fast as it takes bytes. Never blocks: a line that does not fit is dropped
// and counted, never cut.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/operator_commands.hpp"
#include "hal/services.hpp"

namespace firmware {

class LinkTransmitter {
 public:
  static constexpr std::size_t kBufferBytes = 2048;
  // The longest line the firmware sends, "OK " included (a production-log record is
  // about 170).
  static constexpr std::size_t kMaxLineBytes = 240;

  // `length` bytes and a newline.
  void send(const char* text, std::size_t length);
  // "OK" or "OK <text>".
  void ok(const char* text);
  // "ERR <code> <message>".
  void error(ErrorCode code, const char* message);
  // As much as the port takes now.
  void flush(hal::SerialPort& port);
  // Whether the longest line would fit now (listings go out as the buffer drains).
  bool has_room_for_a_line() const { return kBufferBytes - size_ > kMaxLineBytes + 1; }
  std::uint32_t dropped_lines() const { return dropped_; }

 private:
  std::uint8_t buffer_[kBufferBytes] = {};
  std::size_t size_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace firmware

// Turns the operator link's byte stream into lines. Bounded: an overlong line is
// discarded up to its newline and reported once; a line with binary bytes is reported
// and discarded. Neither ever reaches a command handler.
#pragma once

#include <cstddef>
#include <cstdint>

namespace firmware {

class LineAssembler {
 public:
  static constexpr std::size_t kMaxLine = 96;

  enum class Event : std::uint8_t { none, line, too_long, binary };

  Event feed(std::uint8_t byte) {
    if (byte == '\n') {
      const Event e = too_long_ ? Event::too_long : (binary_ ? Event::binary : Event::line);
      complete_length_ = length_;
      length_ = 0;
      too_long_ = false;
      binary_ = false;
      return e;
    }
    if (byte == '\r') {
      return Event::none;  // CR LF from terminal programs
    }
    const bool printable = (byte >= 0x20U && byte < 0x7FU) || byte == '\t';
    if (!printable) {
      binary_ = true;
    }
    if (length_ < kMaxLine) {
      line_[length_++] = printable ? static_cast<char>(byte) : '?';
    } else {
      too_long_ = true;
    }
    return Event::none;
  }

  const char* line() const { return line_; }
  std::size_t length() const { return complete_length_; }

 private:
  char line_[kMaxLine] = {};
  std::size_t length_ = 0;
  std::size_t complete_length_ = 0;
  bool too_long_ = false;
  bool binary_ = false;
};

}  // namespace firmware

#include "firmware/link_transmitter.hpp"

#include "firmware/text.hpp"

namespace firmware {

void LinkTransmitter::send(const char* text, std::size_t length) {
  if (size_ + length + 1 > sizeof(buffer_)) {
    ++dropped_;
    return;
  }
  for (std::size_t i = 0; i < length; ++i) {
    buffer_[size_++] = static_cast<std::uint8_t>(text[i]);
  }
  buffer_[size_++] = '\n';
}

void LinkTransmitter::ok(const char* text) {
  char line[kMaxLineBytes + 4];
  TextWriter w(line, sizeof(line));
  w.text("OK");
  if (text[0] != '\0') {
    w.character(' ').text(text);
  }
  send(w.data(), w.size());
}

void LinkTransmitter::error(ErrorCode error, const char* message) {
  char line[128];
  TextWriter w(line, sizeof(line));
  w.text("ERR ").integer(code(error)).character(' ').text(message);
  send(w.data(), w.size());
}

void LinkTransmitter::flush(hal::SerialPort& port) {
  if (size_ == 0) {
    return;
  }
  const std::size_t written = port.write(buffer_, size_);
  for (std::size_t i = written; i < size_; ++i) {
    buffer_[i - written] = buffer_[i];
  }
  size_ -= written;
}

}  // namespace firmware

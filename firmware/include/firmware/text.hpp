// Text for the operator link without <cstdio>: a bounded line writer and number
// parsing. Nothing here allocates, and nothing can write past its buffer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace firmware {

// Appends to a fixed buffer; once full it stops and remembers that it overflowed.
class TextWriter {
 public:
  TextWriter(char* buffer, std::size_t capacity) : buffer_(buffer), capacity_(capacity) {}

  TextWriter& text(const char* s);
  TextWriter& text(const char* s, std::size_t length);
  TextWriter& character(char c);
  TextWriter& integer(std::int64_t value);
  TextWriter& unsigned_integer(std::uint64_t value);
  TextWriter& hex(std::uint32_t value, int digits);
  // Fixed point with `decimals` digits; NaN and infinities print as nan / inf.
  TextWriter& fixed(float value, int decimals);
  // Seven significant digits, trailing zeros dropped (for parameters).
  TextWriter& number(float value);
  TextWriter& trimmed(float value, int decimals);

  std::size_t size() const { return size_; }
  bool overflowed() const { return overflowed_; }
  const char* data() const { return buffer_; }

 private:
  char* buffer_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

// Parses all of [text, text + length) as a decimal number: optional sign, digits, an
// optional fraction and an optional exponent. Anything else, or a value that is not a
// finite float, is refused.
bool parse_float(const char* text, std::size_t length, float& out);

}  // namespace firmware

#include "firmware/text.hpp"

#include "control/numeric.hpp"

namespace firmware {

TextWriter& TextWriter::character(char c) {
  if (size_ + 1 < capacity_) {  // one byte stays free for a terminating NUL
    buffer_[size_++] = c;
    buffer_[size_] = '\0';
  } else {
    overflowed_ = true;
  }
  return *this;
}

TextWriter& TextWriter::text(const char* s) {
  while (*s != '\0') {
    character(*s++);
  }
  return *this;
}

TextWriter& TextWriter::text(const char* s, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    character(s[i]);
  }
  return *this;
}

TextWriter& TextWriter::unsigned_integer(std::uint64_t value) {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10U);
    value /= 10U;
  } while (value != 0U);
  while (n > 0) {
    character(digits[--n]);
  }
  return *this;
}

TextWriter& TextWriter::integer(std::int64_t value) {
  if (value < 0) {
    character('-');
    // Two's complement: the magnitude of INT64_MIN still fits in uint64.
    return unsigned_integer(~static_cast<std::uint64_t>(value) + 1U);
  }
  return unsigned_integer(static_cast<std::uint64_t>(value));
}

TextWriter& TextWriter::hex(std::uint32_t value, int digits) {
  constexpr char kDigits[] = "0123456789abcdef";
  for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4) {
    character(kDigits[(value >> static_cast<unsigned>(shift)) & 0xFU]);
  }
  return *this;
}

// Float arithmetic only (no soft-float doubles on the target): the integer part by
// truncation, the fraction digit by digit, then rounding with carry.
namespace {

// The integer part of 0 <= v < 2^64, in two 32-bit halves: a float's own conversion to
// 64 bits is libgcc's, through double, and would link 2.5 KB of soft double arithmetic
// into the MCU images for it. Both halves are exact: v / 2^32 only moves the exponent,
// and v less its high half is a multiple of v's last place under 2^32.
std::uint64_t whole_part(float v) {
  constexpr float kTwoTo32 = 4294967296.0F;
  const auto high = static_cast<std::uint32_t>(v / kTwoTo32);
  const auto low = static_cast<std::uint32_t>(v - static_cast<float>(high) * kTwoTo32);
  return (static_cast<std::uint64_t>(high) << 32U) | low;
}

}  // namespace

TextWriter& TextWriter::fixed(float value, int decimals) {
  if (value != value) {
    return text("nan");
  }
  if (!control::is_finite(value)) {
    return text(value > 0.0F ? "inf" : "-inf");
  }
  if (value < 0.0F) {
    character('-');
    value = -value;
  }
  constexpr float kLargest = 1e15F;  // beyond this only the integer part means anything
  if (value >= kLargest) {
    return unsigned_integer(whole_part(value));
  }
  std::uint64_t whole = whole_part(value);
  float fraction = value - static_cast<float>(whole);
  std::uint64_t units = 0;
  std::uint64_t scale = 1;
  for (int i = 0; i < decimals; ++i) {
    fraction *= 10.0F;
    const auto digit = static_cast<std::uint32_t>(fraction);
    fraction -= static_cast<float>(digit);
    units = units * 10U + digit;
    scale *= 10U;
  }
  if (fraction >= 0.5F) {
    ++units;
    if (units == scale) {
      units = 0;
      ++whole;
    }
  }
  unsigned_integer(whole);
  if (decimals > 0) {
    character('.');
    for (std::uint64_t place = scale / 10U; place > 0U; place /= 10U) {
      character(static_cast<char>('0' + (units / place) % 10U));
    }
  }
  return *this;
}

// Fixed point with trailing zeros (and a bare point) dropped: 17.900000 is 17.9.
TextWriter& TextWriter::trimmed(float value, int decimals) {
  const std::size_t start = size_;
  fixed(value, decimals);
  bool has_point = false;
  for (std::size_t i = start; i < size_; ++i) {
    has_point = has_point || buffer_[i] == '.';
  }
  while (has_point && !overflowed_ && size_ > start && buffer_[size_ - 1] == '0') {
    --size_;
  }
  if (has_point && !overflowed_ && size_ > start && buffer_[size_ - 1] == '.') {
    --size_;
  }
  if (capacity_ > 0) {
    buffer_[size_] = '\0';
  }
  return *this;
}

// Seven significant digits, a float's own precision (more would print its noise):
// fixed point from 0.01 up, scientific below.
TextWriter& TextWriter::number(float value) {
  constexpr int kSignificant = 7;
  const float magnitude = value < 0.0F ? -value : value;
  if (value != value || !control::is_finite(value) || magnitude == 0.0F) {
    return fixed(value, 0);
  }
  if (magnitude < 0.01F) {
    // Scale by an exact power of ten in one multiplication, so no error accumulates.
    int exponent = 0;
    float power = 1.0F;
    while (magnitude * power < 1.0F && exponent > -45) {
      power *= 10.0F;
      --exponent;
    }
    float mantissa = magnitude * power;
    if (mantissa >= 10.0F) {
      mantissa /= 10.0F;
      ++exponent;
    }
    if (value < 0.0F) {
      character('-');
    }
    trimmed(mantissa, kSignificant - 1);
    character('e');
    return integer(exponent);
  }
  int integer_digits = 0;
  float remaining = magnitude;
  while (remaining >= 1.0F && integer_digits < 12) {
    remaining /= 10.0F;
    ++integer_digits;
  }
  const int decimals = magnitude < 1.0F ? (magnitude < 0.1F ? kSignificant + 1 : kSignificant)
                                        : control::max(0, kSignificant - integer_digits);
  return trimmed(value, decimals);
}

namespace {

// The digits of a decimal number, with or without a fraction: the mantissa, how many
// digits it has and how many of them follow the point. Advances `i` past them.
struct Mantissa {
  std::uint64_t value = 0;
  int digits = 0;
  int fraction_digits = 0;
};
Mantissa parse_mantissa(const char* text, std::size_t length, std::size_t& i) {
  Mantissa m;
  for (; i < length && text[i] >= '0' && text[i] <= '9'; ++i, ++m.digits) {
    m.value = m.value * 10U + static_cast<std::uint64_t>(text[i] - '0');
  }
  if (i < length && text[i] == '.') {
    for (++i; i < length && text[i] >= '0' && text[i] <= '9';
         ++i, ++m.digits, ++m.fraction_digits) {
      m.value = m.value * 10U + static_cast<std::uint64_t>(text[i] - '0');
    }
  }
  return m;
}

// An optional exponent, "e" or "E", a sign and one to three digits. False if it is
// malformed; advances `i` past it.
bool parse_exponent(const char* text, std::size_t length, std::size_t& i, int& exponent) {
  exponent = 0;
  if (i == length || (text[i] != 'e' && text[i] != 'E')) {
    return true;
  }
  ++i;
  bool negative = false;
  if (i < length && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  int digits = 0;
  for (; i < length && text[i] >= '0' && text[i] <= '9'; ++i, ++digits) {
    if (digits < 3) {
      exponent = exponent * 10 + (text[i] - '0');
    }
  }
  exponent = negative ? -exponent : exponent;
  return digits != 0 && digits <= 3;
}

// mantissa x 10^exponent with one rounding where possible: powers of ten up to 1e10 are
// exact in float, so "0.0005" is 5 / 1e4, not 5 divided by ten four times (which lands
// below 5e-4).
float scaled(std::uint64_t mantissa, int exponent) {
  constexpr int kExactPowers = 10;
  float value = static_cast<float>(mantissa);
  while (exponent != 0) {
    const int chunk = exponent > 0 ? (exponent > kExactPowers ? kExactPowers : exponent)
                                   : (exponent < -kExactPowers ? -kExactPowers : exponent);
    float power = 1.0F;
    for (int k = 0; k < (chunk > 0 ? chunk : -chunk); ++k) {
      power *= 10.0F;
    }
    value = chunk > 0 ? value * power : value / power;
    exponent -= chunk;
  }
  return value;
}

}  // namespace

bool parse_float(const char* text, std::size_t length, float& out) {
  std::size_t i = 0;
  bool negative = false;
  if (i < length && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  const Mantissa m = parse_mantissa(text, length, i);
  constexpr int kMaxDigits = 18;  // still exact in 64 bits
  if (m.digits == 0 || m.digits > kMaxDigits) {
    return false;
  }
  int exponent = 0;
  if (!parse_exponent(text, length, i, exponent) || i != length) {
    return false;
  }
  exponent -= m.fraction_digits;
  if (m.value == 0U) {
    out = negative ? -0.0F : 0.0F;
    return true;
  }
  // Range check on the decimal exponent before any arithmetic, so nothing overflows.
  // The value is below 10^(digits + exponent); float reaches 3.4e38.
  const int magnitude = exponent + m.digits;
  if (magnitude > 38 || magnitude < -45) {
    return false;
  }
  const float value = scaled(m.value, exponent);
  if (!control::is_finite(value)) {
    return false;
  }
  out = negative ? -value : value;
  return true;
}

}  // namespace firmware

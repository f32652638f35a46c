// The operator link's output as docs/protocol.md defines it, line by line: what the
// operator-link fuzz target holds every line the firmware sends to. Each check is one a
// terminal program or a plotting script relies on.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/cycle.hpp"
#include "firmware/faults.hpp"
#include "firmware/operator_commands.hpp"
#include "firmware/parameter_table.hpp"
#include "fuzz_check.hpp"

namespace saw::fuzz {

// Firmware::kMaxLineBytes (private there): the longest line the firmware sends.
inline constexpr std::size_t kMaxLineBytes = 240;

inline std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ' ') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

// A decimal as TextWriter::fixed prints a finite value: -?digits(.digits)?. NaN and the
// infinities print as nan/inf, which must never reach the link.
inline bool is_fixed_decimal(std::string_view s) {
  std::size_t i = s.starts_with('-') ? 1 : 0;
  const std::size_t digits_from = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    ++i;
  }
  if (i == digits_from) {
    return false;
  }
  if (i < s.size() && s[i] == '.') {
    const std::size_t fraction_from = ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      ++i;
    }
    if (i == fraction_from) {
      return false;
    }
  }
  return i == s.size();
}

// A whole word as a finite number (TextWriter::number may use an exponent), or fail.
inline double number_of(std::string_view word, const char* what) {
  const std::string text(word);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  require(!text.empty() && end == text.c_str() + text.size() && std::isfinite(v), what);
  return v;
}

inline bool is_state_name(std::string_view s) {
  for (int i = 0; i < static_cast<int>(firmware::CycleState::count_); ++i) {
    if (s == firmware::name(static_cast<firmware::CycleState>(i))) {
      return true;
    }
  }
  return false;
}

// Whether a printed value is within [low, high]. Printing rounds to seven significant
// digits, so the limits get that much room.
inline bool printed_within(double v, const firmware::ParameterInfo& p, float low, float high) {
  const double slack = 1e-6 * static_cast<double>(p.maximum - p.minimum);
  return v >= static_cast<double>(low) - slack && v <= static_cast<double>(high) + slack;
}

// A printed parameter value within its table limits: garbage must never get a value in
// that the firmware's own validation would refuse.
inline void check_parameter_value(const firmware::ParameterInfo& p, std::string_view value) {
  const double v = number_of(value, "a parameter value is a finite number");
  require(printed_within(v, p, p.minimum, p.maximum),
          "every parameter the link reports is within its table limits");
}

// T <time_ms> <state> <position_m> <feed> <current> <setpoint> <kj> <p0> <p1> <p2> <faults>
//   <no_load_current_a> <measure> <load_lag_s> <speed_lag_s>
inline void check_telemetry(std::string_view line, std::int64_t& last_time_ms) {
  require(line.size() <= kMaxLineBytes, "telemetry line within the longest line");
  const auto w = words(line);
  require(w.size() == 16 && w[0] == "T", "telemetry has its sixteen fields");
  require(is_fixed_decimal(w[12]), "telemetry's no-load current is a finite decimal");
  require(is_fixed_decimal(w[14]) && is_fixed_decimal(w[15]) && !w[14].starts_with('-') &&
              !w[15].starts_with('-'),
          "telemetry's identified lags are finite, not negative decimals");
  require(w[13] == "0" || w[13] == "1" || w[13] == "2", "telemetry's measure is 0, 1 or 2");
  require(is_fixed_decimal(w[1]) && !w[1].starts_with('-') && w[1].find('.') == w[1].npos,
          "telemetry time is a whole number of ms");
  const auto time_ms = static_cast<std::int64_t>(number_of(w[1], "telemetry time"));
  require(time_ms > last_time_ms, "telemetry time increases line by line");
  last_time_ms = time_ms;
  require(is_state_name(w[2]), "telemetry state is a cycle state's name");
  for (std::size_t i = 3; i <= 10; ++i) {
    require(is_fixed_decimal(w[i]), "telemetry values are finite decimals (no nan, no inf)");
  }
  require(w[11].size() == 4, "telemetry faults are four hex digits");
  unsigned long mask = 0;
  for (const char c : w[11]) {
    const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
    require(hex, "telemetry faults are lower-case hex");
    mask = mask * 16U + static_cast<unsigned long>(c <= '9' ? c - '0' : c - 'a' + 10);
  }
  require((mask >> static_cast<unsigned>(firmware::kFaultCount)) == 0U,
          "telemetry faults name only faults of the table");
}

// Any reply or listing line: OK [text] or ERR <code> <message>, printable, bounded, and
// no value in it a NaN, an infinity, or a parameter outside its limits.
inline void check_reply(std::string_view line) {
  require(line.size() <= kMaxLineBytes, "a reply within the longest line");
  for (const char c : line) {
    require(c >= 0x20 && c < 0x7F, "a reply is printable ASCII, without tabs");
  }
  if (line.starts_with("ERR ")) {
    const auto w = words(line);
    require(w.size() >= 3 && is_fixed_decimal(w[1]) && w[1].find('.') == w[1].npos &&
                !w[1].starts_with('-'),
            "ERR <code> <message>");
    const double code = number_of(w[1], "error code");
    require(code >= firmware::code(firmware::kFirstErrorCode) &&
                code <= firmware::code(firmware::kLastErrorCode),
            "an error code of the protocol's table");
    require(!w[2].empty(), "an error has a message");
    return;
  }
  if (line == "OK") {
    return;
  }
  require(line.starts_with("OK ") && line.size() > 3 && line[3] != ' ',
          "a line is OK, OK <text>, ERR <code> <message> or telemetry");
  for (const std::string_view word : words(line.substr(3))) {
    const std::size_t eq = word.find('=');
    if (eq == word.npos) {
      continue;
    }
    const std::string_view value = word.substr(eq + 1);
    require(value.find("nan") == value.npos && value.find("inf") == value.npos,
            "no reported value is a NaN or an infinity");
    const std::string name(word.substr(0, eq));
    const int index = firmware::find_parameter(name.c_str(), name.size());
    if (index >= 0) {
      check_parameter_value(firmware::kParameters[index], value);
    }
  }
}

// Item i of a PARAMS listing: OK <name>=<value> <unit> [<min>, <max>], in table order.
inline void check_parameter_item(std::string_view line, std::size_t i) {
  const firmware::ParameterInfo& p = firmware::kParameters[i];
  const std::string head = std::string("OK ") + p.name + "=";
  require(line.starts_with(head), "PARAMS lists the parameters in table order");
  const auto w = words(line.substr(head.size()));
  require(w.size() == 4 && w[1] == p.unit && w[2].starts_with('[') && w[2].ends_with(',') &&
              w[3].ends_with(']'),
          "a PARAMS line is <name>=<value> <unit> [<min>, <max>], whole");
  check_parameter_value(p, w[0]);
  const double low = number_of(w[2].substr(1, w[2].size() - 2), "PARAMS minimum");
  const double high = number_of(w[3].substr(0, w[3].size() - 1), "PARAMS maximum");
  require(
      printed_within(low, p, p.minimum, p.minimum) && printed_within(high, p, p.maximum, p.maximum),
      "PARAMS prints the table's limits");
}

}  // namespace saw::fuzz

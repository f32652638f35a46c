// Error codes of the operator link (docs/protocol.md): `ERR <code> <message>`. Stable:
// tools match on the numbers, so a code is never renumbered or reused.
#pragma once

#include <cstdint>

namespace firmware {

enum class ErrorCode : std::uint8_t {
  unknown_command = 1,
  bad_number = 2,
  out_of_range = 3,
  line_too_long = 4,
  wrong_state = 5,
  syntax = 6,
  binary = 7,
  unknown_parameter = 8,
  storage = 9,
  busy = 10,
  faults_latched = 11,
  log_not_loaded = 12,
  inconsistent = 13,
};

inline constexpr ErrorCode kFirstErrorCode = ErrorCode::unknown_command;
inline constexpr ErrorCode kLastErrorCode = ErrorCode::inconsistent;

constexpr int code(ErrorCode e) {
  return static_cast<int>(e);
}

}  // namespace firmware

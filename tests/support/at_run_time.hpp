// A value the compiler cannot see: for the guard tests, which feed NaN, infinities and
// limits to checks that constant folding would otherwise evaluate (or warn about) at
// compile time, so the test would not exercise the code that runs on the target.
#pragma once

#include <limits>

namespace saw::test {

template <typename T>
T at_run_time(T value) {
  volatile T v = value;
  return v;
}

inline constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace saw::test

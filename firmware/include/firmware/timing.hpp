// The firmware's two control periods and how they nest.
#pragma once

#include <cstdint>

#include "hal/time.hpp"

namespace firmware {

inline constexpr hal::Duration kSpeedPeriod = hal::Duration::milliseconds(5);
inline constexpr hal::Duration kLoadPeriod = hal::Duration::milliseconds(40);
inline constexpr int kTicksPerWindow = 8;  // 5 ms ticks per 40 ms tick
static_assert(kLoadPeriod == kTicksPerWindow * kSpeedPeriod, "40 ms is 8 x 5 ms");

}  // namespace firmware

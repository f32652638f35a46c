// What the 5 ms tick reads from the HAL each period, in engineering units and raw counts:
// shared by the tick (speed_loop.cpp) and its supervisor (supervisor.cpp). Private to
// the firmware library.
#pragma once

#include <cstdint>

#include "firmware/firmware.hpp"

namespace firmware {

struct Firmware::FastInputs {
  std::int64_t now_us;
  hal::Counts saw_counts;
  hal::Counts tach_counts;
  hal::Counts armature_counts;
  bool adc_ok;
  float saw_current_a;
  float speed_rpm;
  float armature_current_a;
  bool emergency_stop;
  bool drive_ready;
  bool at_loading;
  bool at_entry;
  bool log_face;
  bool tail;
  bool forward_limit;
  bool reverse_limit;
};

}  // namespace firmware

// What the 5 ms tick reads from the HAL each period, in raw counts and in engineering
// units: the sample its supervisor, its cycle and its speed loop all work from.
#pragma once

#include <cstdint>

#include "hal/analog.hpp"

namespace firmware {

struct FastInputs {
  std::int64_t now_us = 0;
  hal::Counts saw_counts = 0;
  hal::Counts tach_counts = 0;
  hal::Counts armature_counts = 0;
  bool adc_ok = false;  // every conversion of the tick answered
  float saw_current_a = 0.0F;
  float speed_rpm = 0.0F;  // after the tachometer screen (FastSupervisor)
  float armature_current_a = 0.0F;
  bool emergency_stop = false;
  bool drive_ready = false;
  bool at_loading = false;
  bool at_entry = false;
  bool log_face = false;
  bool tail = false;
  bool forward_limit = false;
  bool reverse_limit = false;
};

}  // namespace firmware

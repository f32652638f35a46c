// What the firmware takes from the board: every HAL interface by reference, and the
// board's analog scaling. The composition root fills this in once per board.
#pragma once

#include "hal/analog.hpp"
#include "hal/digital.hpp"
#include "hal/parameter_store.hpp"
#include "hal/services.hpp"

namespace firmware {

struct Io {
  hal::AnalogInput& saw_current;
  hal::AnalogInput& tachometer;
  hal::AnalogInput& armature_current;
  hal::AnalogOutput& drive_reference;  // the current-loop reference (speed PI output)
  hal::DigitalOutput& drive_forward;
  hal::DigitalOutput& drive_reverse;
  hal::DigitalOutput& computer_select;  // active: the computer drives; else the backup
  hal::DigitalOutput& alarm;
  hal::DigitalInput& emergency_stop;
  hal::DigitalInput& drive_ready;
  hal::DigitalInput& at_loading;
  hal::DigitalInput& at_entry;
  hal::DigitalInput& log_face;
  hal::DigitalInput& tail;
  hal::DigitalInput& forward_limit;
  hal::DigitalInput& reverse_limit;
  hal::Clock& clock;
  hal::PeriodicTimer& speed_timer;  // 5 ms, the higher priority
  hal::PeriodicTimer& load_timer;   // 40 ms
  hal::SerialPort& link;
  hal::Watchdog& watchdog;
  hal::ParameterStore& store;
};

struct Scaling {
  hal::AnalogScaling saw_current;       // A
  hal::AnalogScaling tachometer;        // rpm
  hal::AnalogScaling armature_current;  // A
  hal::AnalogScaling drive_reference;   // A
};

}  // namespace firmware

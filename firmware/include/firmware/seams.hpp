// Link seams: functions the firmware calls whose definition the executable chooses at
// link time. Every image and every test of the firmware alone links the production
// definitions (firmware/src/seams.cpp, the library firmware_seams); the host rig links
// its own, through which the bench and the tests inject faults (tools/rig). So a fault-
// injection hook is no member of the firmware, and no image carries one.
#pragma once

namespace firmware::seams {

// The K_j estimate the 40 ms loop is about to use in the entry or the cut, as the
// estimator gave it. Production: the estimate itself. A fault injection stands here for
// a corrupted word of the estimator's state or an FPU fault, which the firmware must
// catch (estimator_unhealthy) and never use.
float estimate_in_use(float kj_a_per_rpm);

}  // namespace firmware::seams

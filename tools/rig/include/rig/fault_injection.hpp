// The rig's definitions of the firmware's link seams (firmware/seams.hpp), and the
// switches that inject through them. One per thread: a bench runs one saw per thread.
#pragma once

namespace rig {

// Nothing injected: every saw starts so (VirtualSaw's constructor).
void clear_injected_faults();

// The next K_j estimate the 40 ms loop uses in the entry or the cut is NaN, as a
// corrupted word of the estimator's state or an FPU fault would leave it.
void inject_non_finite_estimate();

}  // namespace rig

// The single-precision PID law and speed PI, compiled once so that the target build
// carries (and the size report shows) the code the 5 ms and 40 ms loops run.
#include "control/incremental_pid.hpp"
#include "control/incremental_pi.hpp"

namespace control {

template class IncrementalPid<float>;
template class IncrementalPi<float>;

}  // namespace control

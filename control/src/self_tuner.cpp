// The single-precision tuner is compiled once here, for the target and for the host.
#include "control/self_tuner.hpp"

namespace control {

template class SelfTuner<float>;

}  // namespace control

// The single-precision estimator is compiled once here, for the target and the host.
#include "identification/kj_estimator.hpp"

namespace identification {

template class KjEstimator<float>;

}  // namespace identification

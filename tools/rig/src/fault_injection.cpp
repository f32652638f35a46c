#include "rig/fault_injection.hpp"

#include <limits>

#include "firmware/seams.hpp"

namespace {

// The firmware's loops run on the thread of the saw they belong to.
thread_local bool poison_estimate = false;

}  // namespace

namespace rig {

void clear_injected_faults() {
  poison_estimate = false;
}

void inject_non_finite_estimate() {
  poison_estimate = true;
}

}  // namespace rig

namespace firmware::seams {

float estimate_in_use(float kj_a_per_rpm) {
  if (poison_estimate) {
    poison_estimate = false;
    return std::numeric_limits<float>::quiet_NaN();
  }
  return kj_a_per_rpm;
}

}  // namespace firmware::seams

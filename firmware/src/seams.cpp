// The production definitions of the link seams (firmware/seams.hpp): nothing injected.
#include "firmware/seams.hpp"

namespace firmware::seams {

float estimate_in_use(float kj_a_per_rpm) {
  return kj_a_per_rpm;
}

}  // namespace firmware::seams

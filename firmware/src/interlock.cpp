#include "firmware/interlock.hpp"

#include "control/numeric.hpp"

namespace firmware {

DirectionInterlock::Outputs DirectionInterlock::update(Direction wanted, float speed_rpm,
                                                       float standstill_rpm, float dead_time_s,
                                                       float dt_s) {
  const bool still = control::abs(speed_rpm) < standstill_rpm;
  still_s_ = still ? still_s_ + dt_s : 0.0F;
  released_s_ += dt_s;
  if (wanted != engaged_) {
    if (engaged_ != Direction::none) {
      // Release only from a standstill that has lasted the dead time.
      if (still_s_ >= dead_time_s) {
        engaged_ = Direction::none;
        released_s_ = 0.0F;
      }
    } else if (wanted != Direction::none &&  // GCOVR_EXCL_BR_LINE: never none here (below)
               still_s_ >= dead_time_s && released_s_ >= dead_time_s) {
      // wanted differs from engaged_, which is none: the first test cannot fail. It states
      // the rule; its false branch is excluded from coverage.
      engaged_ = wanted;
    }
  }
  return {engaged_ == Direction::forward, engaged_ == Direction::reverse};
}

void DirectionInterlock::adopt(float speed_rpm, float standstill_rpm) {
  if (speed_rpm >= standstill_rpm) {
    engaged_ = Direction::forward;
  } else if (speed_rpm <= -standstill_rpm) {
    engaged_ = Direction::reverse;
  } else {
    engaged_ = Direction::none;
  }
  still_s_ = 0.0F;
  released_s_ = 0.0F;
}

}  // namespace firmware

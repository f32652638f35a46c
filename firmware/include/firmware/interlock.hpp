// The direction interlock of the DC drive's forward and reverse contactors. Safety logic
// on numbers, in a file of its own so that coverage and the mutation check
// (docs/reliability.md) hold it to 100 %.
#pragma once

#include <cstdint>

namespace firmware {

enum class Direction : std::uint8_t { none, forward, reverse };

// Forward and reverse are never asserted together, and a direction is released and
// another engaged only after the carriage has stood still for the dead time, with the
// dead time again between the release and the new engagement.
class DirectionInterlock {
 public:
  struct Outputs {
    bool forward;
    bool reverse;
  };

  Outputs update(Direction wanted, float speed_rpm, float standstill_rpm, float dead_time_s,
                 float dt_s);
  // At a take-over from the backup the carriage may already be moving: engage the
  // direction it is moving in (that is no change of direction), or none at standstill.
  void adopt(float speed_rpm, float standstill_rpm);
  // An immediate release, for faults where the drive itself must stop (emergency stop).
  void release() {
    engaged_ = Direction::none;
    still_s_ = 0.0F;
  }
  Direction engaged() const { return engaged_; }

 private:
  Direction engaged_ = Direction::none;
  float still_s_ = 0.0F;     // how long the carriage has been at standstill
  float released_s_ = 0.0F;  // how long since the last release
};

}  // namespace firmware

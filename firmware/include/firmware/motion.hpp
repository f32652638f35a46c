// Motion of the carriage as the 5 ms loop sees it: the direction interlock, a position
// estimate from the tachometer, and the speed reference ramp. Plain logic on numbers.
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

// Position along the rails from the tachometer, pinned to the cams when they are seen.
class Odometry {
 public:
  void integrate(float speed_rpm, float feed_per_rpm_m_s, float dt_s) {
    position_m_ += speed_rpm * feed_per_rpm_m_s * dt_s;
  }
  // A cam at `cam_m` of half-width `half_width_m` is active now; `speed_rpm` tells
  // which edge the carriage came in by.
  void on_cam(bool active, float cam_m, float half_width_m, float speed_rpm, float standstill_rpm);
  void set(float position_m) { position_m_ = position_m; }
  float position_m() const { return position_m_; }

 private:
  float position_m_ = 0.0F;
  bool cam_was_active_ = false;
};

// The speed reference, moved towards its target at the acceleration limit when the
// magnitude grows and at the braking limit when it shrinks.
class SpeedRamp {
 public:
  float step(float target_rpm, float accel_rpm_per_s, float brake_rpm_per_s, float dt_s);
  void set(float rpm) { value_rpm_ = rpm; }
  float value_rpm() const { return value_rpm_; }

 private:
  float value_rpm_ = 0.0F;
};

// Largest speed from which the carriage can still slow to `final_rpm` within
// `distance_m` at `brake_rpm_per_s`: v^2 = v_final^2 + 2 a d, in rpm.
float approach_speed_rpm(float distance_m, float final_rpm, float brake_rpm_per_s,
                         float feed_per_rpm_m_s);

}  // namespace firmware

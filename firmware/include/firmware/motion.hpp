// Motion of the carriage as the 5 ms loop sees it: a position estimate from the
// tachometer and the speed reference ramp (the direction interlock is interlock.hpp).
// Plain logic on numbers.
#pragma once

#include <cstdint>

#include "firmware/interlock.hpp"

namespace firmware {

// Position along the rails from the tachometer, pinned to the cams when they are seen.
class Odometry {
 public:
  void integrate(float speed_rpm, float feed_per_rpm_m_s, float dt_s) {
    position_m_ += speed_rpm * feed_per_rpm_m_s * dt_s;
  }
  // A cam at `cam_m` of half-width `half_width_m` is active now; `speed_rpm` tells
  // which edge the carriage came in by.
  void on_cam(bool active, float cam_m, float half_width_m, float speed_rpm, float standstill_rpm);
  void set(float position_m) {
    position_m_ = position_m;
    trusted_ = true;
  }
  float position_m() const { return position_m_; }
  // After a tachometer fault the integral is worthless until a cam is met again.
  void distrust() { trusted_ = false; }
  bool trusted() const { return trusted_; }

 private:
  float position_m_ = 0.0F;
  bool trusted_ = true;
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

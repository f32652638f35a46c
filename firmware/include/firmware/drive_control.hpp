// The carriage drive as the 5 ms loop commands it: the direction interlock, the speed
// ramp, the planned-move prefilter and the incremental speed PI, from the cycle's
// direction and target to the current reference and the contactors. Numbers in,
// numbers out; the 5 ms loop writes them to the pins. Defined in the header, so the 5 ms
// tick inlines it (docs/performance.md).
#pragma once

#include "control/incremental_pi.hpp"
#include "control/numeric.hpp"
#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/derived_config.hpp"
#include "firmware/interlock.hpp"
#include "firmware/motion.hpp"
#include "firmware/timing.hpp"

namespace firmware {

// What goes to the drive this tick.
struct DriveCommand {
  bool computer_in_control = false;  // the select relay: else the analog backup drives
  bool forward = false;
  bool reverse = false;
  float current_a = 0.0F;    // the current loop's reference, the PI's output
  bool pi_at_limit = false;  // the PI sat on its current limit
};

class DriveControl {
 public:
  explicit DriveControl(const control::PiConfig<float>& pi) : speed_pi_(pi) {}

  // At start-up: a fresh PI for the configuration in force.
  void configure(const control::PiConfig<float>& pi) {
    speed_pi_ = control::IncrementalPi<float>(pi);
  }
  // A new configuration: the PI is rebuilt around the current it gives now, so the
  // change is bumpless.
  void reconfigure(const control::PiConfig<float>& pi) {
    const float output = speed_pi_.output();
    speed_pi_ = control::IncrementalPi<float>(pi);
    speed_pi_.initialise(output, 0.0F);
  }
  // At a take-over from the backup the carriage may already be moving: engage the
  // direction it moves in (no change of direction), or none at standstill.
  void adopt_motion(float speed_rpm, float standstill_rpm) {
    interlock_.adopt(speed_rpm, standstill_rpm);
  }
  DriveCommand step(const CycleOutputs& out, CycleState state, float speed_rpm,
                    float armature_current_a, const Config& c, const FastLimits& limits);

  Direction engaged() const { return interlock_.engaged(); }
  float reference_rpm() const { return ramp_.value_rpm(); }

 private:
  // The backup drives: the computer tracks it, so a take-over starts exactly where the
  // backup is.
  DriveCommand track_backup(float speed_rpm, float armature_current_a, const Config& c);
  float reference(const CycleOutputs& out, CycleState state, DirectionInterlock::Outputs dirs,
                  const Config& c, const FastLimits& limits);
  void feed_forward(const CycleOutputs& out, float reference_rpm, const Config& c);

  DirectionInterlock interlock_{};
  SpeedRamp ramp_{};
  float filtered_reference_rpm_ = 0.0F;
  float previous_reference_rpm_ = 0.0F;
  float feed_forward_a_ = 0.0F;  // in the PI's output now
  control::IncrementalPi<float> speed_pi_;
};

namespace drive_detail {

inline constexpr float kDt = kSpeedPeriod.as_seconds();

// The moves the cycle plans itself (not the load loop's feed): the prefilter is on.
constexpr bool planned_move(CycleState s) {
  return s == CycleState::approach || s == CycleState::entry || s == CycleState::return_to_entry ||
         s == CycleState::return_to_loading;
}

}  // namespace drive_detail

inline DriveCommand DriveControl::track_backup(float speed_rpm, float armature_current_a,
                                               const Config& c) {
  // The ramp sits on the measured speed and the PI on the measured armature current,
  // which is the backup's command.
  ramp_.set(speed_rpm);
  filtered_reference_rpm_ = speed_rpm;
  speed_pi_.initialise(armature_current_a, 0.0F);
  previous_reference_rpm_ = speed_rpm;
  feed_forward_a_ = 0.0F;
  interlock_.adopt(speed_rpm, c.standstill_rpm);
  return {};
}

// The speed reference of this tick: the target in the engaged direction only (else
// brake towards standstill), ramped, capped in the entry, and prefiltered in a planned
// move.
inline float DriveControl::reference(const CycleOutputs& out, CycleState state,
                                     DirectionInterlock::Outputs dirs, const Config& c,
                                     const FastLimits& limits) {
  const float k1 = c.feed_per_rpm_m_s;
  float target = out.target_rpm;
  if ((target > 0.0F && !dirs.forward) || (target < 0.0F && !dirs.reverse)) {
    target = 0.0F;
  }
  const float accel = c.acceleration_m_s2 / k1;
  const float braking_m_s2 = control::max(c.braking_m_s2, out.braking_m_s2);
  const float brake = (out.braking ? braking_m_s2 : c.acceleration_m_s2) / k1;
  float reference = ramp_.step(target, accel, brake, drive_detail::kDt);
  if (state == CycleState::entry && !out.in_air && !out.sliver) {
    // The entry feed limit holds at every tick, not just on average; in the scanned air
    // before an opening cut's wood the cycle's own plan brings it down to it in time, and
    // past a scanned entry a sliver too faint to identify steps it up (cycle.cpp).
    reference = control::min(reference, limits.entry_rpm);
    ramp_.set(reference);
  }
  // The prefilter 1/(tau s + 1), tau = tau_n, cancels the PI's zero: the carriage then
  // follows a planned move (approach, entry, returns) without overshoot, so the entry
  // feed limit holds at the carriage and the cams are met. In the cut and the tail stop
  // it is off: the load loop needs the fast reference response (docs/firmware.md).
  filtered_reference_rpm_ =
      drive_detail::planned_move(state)
          ? filtered_reference_rpm_ + limits.prefilter_gain * (reference - filtered_reference_rpm_)
          : reference;
  return filtered_reference_rpm_;
}

inline DriveCommand DriveControl::step(const CycleOutputs& out, CycleState state, float speed_rpm,
                                       float armature_current_a, const Config& c,
                                       const FastLimits& limits) {
  if (!out.computer_in_control) {
    return track_backup(speed_rpm, armature_current_a, c);
  }
  if (out.drive_off) {
    interlock_.release();
  }
  const auto dirs = interlock_.update(out.drive_off ? Direction::none : out.direction, speed_rpm,
                                      c.standstill_rpm, c.direction_dead_time_s, drive_detail::kDt);
  const float filtered_rpm = reference(out, state, dirs, c, limits);
  DriveCommand command;
  command.computer_in_control = true;
  command.forward = dirs.forward;
  command.reverse = dirs.reverse;
  if (dirs.forward || dirs.reverse) {
    feed_forward(out, filtered_rpm, c);
    command.current_a = speed_pi_.step(filtered_rpm - speed_rpm);
    command.pi_at_limit = speed_pi_.at_limit();
  } else {
    ramp_.set(0.0F);
    filtered_reference_rpm_ = 0.0F;
    previous_reference_rpm_ = 0.0F;
    feed_forward_a_ = 0.0F;
    speed_pi_.initialise(0.0F, 0.0F);
  }
  return command;
}

// The reference's slope as current, where the cycle asks for it: into the PI's output
// as it changes, so that the PI keeps only the feedback's share. Without it the speed
// lags a ramp by the PI's time constant, 25 ms of a knot that lasts a hundred.
inline void DriveControl::feed_forward(const CycleOutputs& out, float reference_rpm,
                                       const Config& c) {
  float feed_forward_a = 0.0F;
  if (out.feed_forward_rpm_per_s_per_a > 0.0F) {
    const float slope_rpm_s = (reference_rpm - previous_reference_rpm_) / drive_detail::kDt;
    // Braking only: a return as fast would run into the next knot of a cluster.
    feed_forward_a = control::clamp(slope_rpm_s / out.feed_forward_rpm_per_s_per_a,
                                    -c.armature_current_limit_a, 0.0F);
  }
  previous_reference_rpm_ = reference_rpm;
  speed_pi_.shift(feed_forward_a - feed_forward_a_);
  feed_forward_a_ = feed_forward_a;
}

}  // namespace firmware

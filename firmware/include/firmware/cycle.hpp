// The carriage cycle (docs/firmware.md draws it): idle at loading, approach, entry, cut,
// tail stop, return, set next board, and back to loading after the last board; with
// hold, stop, fault and backup reachable from everywhere. It runs in the 5 ms tick and
// decides the direction and the speed target; it never touches the HAL.
#pragma once

#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/faults.hpp"
#include "firmware/motion.hpp"

namespace firmware {

enum class CycleState : std::uint8_t {
  idle,               // at the loading position, drive off
  approach,           // forward to the saw entry point
  entry,              // constant low feed into the log, current loop open
  cut,                // closed-loop self-tuning feed
  tail_stop,          // braking as the tail leaves the blade
  return_to_entry,    // fast reverse to the entry point
  set_next_board,     // at the entry point, waiting for the next board
  return_to_loading,  // after the last board
  hold,               // feed hold: stopped in place, resumable
  stopping,           // operator stop or a stopping fault: decelerating
  stopped,            // at standstill, drive off, cycle aborted
  backup,             // the analog backup drives; the computer tracks it
  count_,
};

const char* name(CycleState s);

// The blade is in the wood or about to be: the states that identify K_j and watch for
// knots.
constexpr bool in_wood(CycleState s) {
  return s == CycleState::entry || s == CycleState::cut;
}

enum class CycleCommand : std::uint8_t {
  log_loaded,
  start,
  stop,
  hold,
  resume,
  next_board,
  last_board,  // no more boards: return to loading
  home,        // from stopped: return to loading
  reset,       // clear faults whose cause has gone
  to_backup,
  to_computer,
};

enum class CommandResult : std::uint8_t {
  accepted,
  wrong_state,
  faults_latched,
  log_not_loaded,
  plane_outside_log,  // the setworks plane misses both ends of the scanned log
};

// What the cycle needs from the rest of the 5 ms tick and from the 40 ms loop.
struct CycleInputs {
  float speed_rpm = 0.0F;
  float position_m = 0.0F;  // odometry, 0 at the loading cam
  bool at_loading = false;
  bool at_entry = false;
  bool log_face = false;
  bool tail = false;
  float cut_feed_rpm = 0.0F;           // the 40 ms loop's feed (cut, and entry guard)
  bool estimator_ready = false;        // the one-shot start has its estimate
  float cut_braking_m_s2 = 0.0F;       // what the drive can brake in the cut (0: unknown)
  float knot_rpm_per_s_per_a = 0.0F;   // through a knot: the carriage's acceleration per
                                       // armature amp, as identified (0: no knot, unknown)
  bool current_gone = false;           // the load current has fallen to no-load in the cut
  bool cutting_current = false;        // the saw is under load (for a take-over)
  bool faint_load = false;             // too little load for the entry's batch to count
  Reaction reaction = Reaction::warn;  // the worst latched fault
  bool drive_feedback_ok = true;       // tachometer and drive trustworthy (else drive off)
  bool position_trusted = true;        // the odometry has met a cam since its last fault
  float wood_from_m = 0.0F;            // where this pass's plane enters the wood, past the face
  float air_from_m = 0.0F;             // where it leaves the wood before the tail (0: at it)
  bool plane_scanned = false;          // the pass has its plane through a scanned log
};

struct CycleOutputs {
  Direction direction = Direction::none;
  float target_rpm = 0.0F;    // signed
  bool braking = false;       // use the braking rate rather than the normal deceleration
  float braking_m_s2 = 0.0F;  // that rate, when above the configured braking_m_s2
  float feed_forward_rpm_per_s_per_a = 0.0F;  // the reference's slope as current (0: none)
  bool drive_off = false;                     // release the directions and the reference at once
  bool computer_in_control = true;
  bool cutting = false;          // the blade is in the wood (for the estimator)
  float cut_position_m = -1.0F;  // how far the blade is into the log, estimated
  bool face_missing = false;     // the entry has gone too far without the log face
  bool entry_stalled = false;    // the entry has gone too far without a K_j estimate
  bool in_air = false;           // the entry's blade before an opening cut's scanned wood
  bool sliver = false;           // past a scanned entry, its load still too faint
};

class CarriageCycle {
 public:
  CycleState state() const { return state_; }
  CommandResult command(CycleCommand c, bool faults_latched);
  CycleOutputs step(const CycleInputs& in, const Config& config, float dt_s);

  bool log_loaded() const { return log_loaded_; }
  std::uint32_t boards_cut() const { return boards_; }
  // How the last cut ended: by the tail sensor, or by the current cross-check.
  bool last_end_by_tail_sensor() const { return ended_by_tail_; }
  // Set when the tail stop came from the current alone (the sensor disagreed).
  bool tail_disagreement() const { return tail_disagreement_; }
  float entry_travel_m() const { return entry_travel_m_; }
  // The length of the last board cut: from the tail sensor where it fired, else from
  // where the current ended the cut.
  float last_board_length_m() const { return board_length_m_; }

 private:
  void enter(CycleState s);
  bool moving_state() const;
  bool command_any_time(CycleCommand c);
  CommandResult command_from_state(CycleCommand c);
  void react_to_faults(const CycleInputs& in, CycleOutputs& out);
  void resolve_takeover(const CycleInputs& in, bool still, float standstill_rpm);
  void step_approach(const CycleInputs& in, const Config& c, CycleOutputs& out);
  void step_entry(const CycleInputs& in, const Config& c, CycleOutputs& out);
  void step_sliver(const CycleInputs& in, const Config& c, CycleOutputs& out);
  void step_cut(const CycleInputs& in, const Config& c, CycleOutputs& out);
  void step_tail_stop(const CycleInputs& in, const Config& c, bool still, CycleOutputs& out);
  void step_return(const CycleInputs& in, const Config& c, bool still, CycleOutputs& out);

  CycleState state_ = CycleState::idle;
  CycleState held_ = CycleState::idle;  // the state a hold resumes
  bool log_loaded_ = false;
  bool face_seen_ = false;
  bool tail_seen_ = false;
  float tail_position_m_ = 0.0F;
  float stop_at_m_ = 0.0F;           // where the tail stop brings the carriage to rest
  float tail_stop_from_rpm_ = 0.0F;  // the feed when it began: it never speeds up
  float board_length_m_ = 0.0F;
  float face_position_m_ = 0.0F;
  float entry_start_m_ = 0.0F;
  float entry_travel_m_ = 0.0F;
  float sliver_rpm_ = 0.0F;        // an opening cut's sliver: its feed, stepped up
  float sliver_step_at_m_ = 0.0F;  // and where it may step again
  bool ended_by_tail_ = false;
  bool tail_disagreement_ = false;
  bool reaching_cam_ = false;  // a return has found its cam and is stopping on it
  std::uint32_t boards_ = 0;
};

}  // namespace firmware

#include "firmware/cycle.hpp"

#include "control/numeric.hpp"

namespace firmware {
namespace {

// The log face must appear within this distance of the entry cam (the entry gap is
// 0.15 m), or there is no log where one should be.
constexpr float kFaceSearchM = 0.6F;
// An entry that cannot start the estimator within this much wood is abandoned.
constexpr float kEntryGiveUpM = 1.0F;
// Where the tail stop plans to bring the carriage to rest, past the exit.
constexpr float kExitOvertravelM = 0.02F;
// A planned arrival at a cam is down to its final speed this far before the point: the
// carriage trails a decelerating reference by a T_N and needs about 4 T_N more to settle,
// and a heavy log's loop is the slower.
constexpr float kSettleM = 0.10F;
// A plane that enters the log partway along is at the entry feed this much before the
// scanned wood (and kAirSettleM more): the scan takes the log as a cone between its ends'
// widths, so the wood starts no earlier than it says but for a swell between the ends,
// and a load seen in the air takes the entry feed at once.
constexpr float kAirMarginM = 0.05F;
// There the settling is planned tighter than at a cam, where the carriage must stop on
// it: 4 T_N at the entry feed is 1.6 cm with the configured T_N, and every centimetre of
// it is sawn at the entry feed. Arriving a little fast costs no more than the margin.
constexpr float kAirSettleM = 0.03F;
// Past a scanned pass's entry, a sliver too faint to identify has its feed doubled this
// often (step_sliver).
constexpr float kSliverStepM = 0.10F;

// Where a planned move must be at its final speed, and how fast it may go before.
struct Arrival {
  float point_m;
  float final_rpm;
  float cap_m_min;
  float settle_m;  // down to the final speed this far before the point
};

// The fastest forward speed at `position_m` that is down to the final speed settle_m
// before the point, with the speed loop's lag planned in (the reference prefilter, then
// the loop), at no more than the cap.
float arrival_rpm(const Arrival& a, float position_m, float speed_rpm, const Config& c) {
  const float k1 = c.feed_per_rpm_m_s;
  const float lag_m =
      control::abs(speed_rpm) * k1 * (c.speed_reference_filter_s + c.speed_loop_time_constant_s);
  const float to_point = a.point_m - a.settle_m - position_m - lag_m;
  const float profile = approach_speed_rpm(to_point, a.final_rpm, c.acceleration_m_s2 / k1, k1);
  return control::min(rpm_from_m_min(a.cap_m_min, k1), profile);
}

}  // namespace

const char* name(CycleState s) {
  constexpr const char* kNames[] = {
      "idle",           "approach",          "entry", "cut",      "tail_stop", "return_to_entry",
      "set_next_board", "return_to_loading", "hold",  "stopping", "stopped",   "backup"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(CycleState::count_));
  return kNames[static_cast<int>(s)];
}

bool CarriageCycle::moving_state() const {
  switch (state_) {
    case CycleState::approach:
    case CycleState::entry:
    case CycleState::cut:
    case CycleState::tail_stop:
    case CycleState::return_to_entry:
    case CycleState::return_to_loading:
      return true;
    default:
      return false;
  }
}

void CarriageCycle::enter(CycleState s) {
  state_ = s;
  reaching_cam_ = false;
  sliver_rpm_ = 0.0F;  // an entry, new or resumed, starts at the entry feed
}

// The commands that always act, faults or not: they only ever make the carriage safer
// (or are the reset itself). True if `c` is one of them.
bool CarriageCycle::command_any_time(CycleCommand c) {
  switch (c) {
    case CycleCommand::stop:
      if (state_ != CycleState::stopped && state_ != CycleState::backup) {
        enter(CycleState::stopping);
      }
      return true;
    case CycleCommand::hold:
      if (moving_state()) {
        held_ = state_;
        enter(CycleState::hold);
      }
      return true;
    case CycleCommand::reset:
      return true;  // the caller clears the faults
    case CycleCommand::to_backup:
      enter(CycleState::backup);
      return true;
    default:
      return false;
  }
}

// The commands that move the carriage on: each only from its own state.
CommandResult CarriageCycle::command_from_state(CycleCommand c) {
  // From this state, to that one, and what else the command does.
  const auto from = [this](CycleState required, CycleState next) {
    if (state_ != required) {
      return CommandResult::wrong_state;
    }
    enter(next);
    return CommandResult::accepted;
  };
  switch (c) {
    case CycleCommand::log_loaded:
      if (state_ != CycleState::idle) {
        return CommandResult::wrong_state;
      }
      log_loaded_ = true;
      return CommandResult::accepted;
    case CycleCommand::start:
      if (state_ != CycleState::idle) {
        return CommandResult::wrong_state;
      }
      if (!log_loaded_) {
        return CommandResult::log_not_loaded;
      }
      boards_ = 0;
      enter(CycleState::approach);
      return CommandResult::accepted;
    case CycleCommand::resume:
      return from(CycleState::hold, held_);
    case CycleCommand::next_board:
      if (state_ == CycleState::set_next_board) {
        face_seen_ = false;
        tail_seen_ = false;
        entry_travel_m_ = 0.0F;
      }
      return from(CycleState::set_next_board, CycleState::entry);
    case CycleCommand::last_board:
      return from(CycleState::set_next_board, CycleState::return_to_loading);
    case CycleCommand::home:
      return from(CycleState::stopped, CycleState::return_to_loading);
    case CycleCommand::to_computer: {
      // step() decides cut or stop from what it sees.
      const CommandResult r = from(CycleState::backup, CycleState::stopped);
      held_ = r == CommandResult::accepted ? CycleState::backup : held_;
      return r;
    }
    default:
      return CommandResult::wrong_state;
  }
}

CommandResult CarriageCycle::command(CycleCommand c, bool faults_latched) {
  if (command_any_time(c)) {
    return CommandResult::accepted;
  }
  if (faults_latched && c != CycleCommand::log_loaded) {
    return CommandResult::faults_latched;
  }
  return command_from_state(c);
}

void CarriageCycle::react_to_faults(const CycleInputs& in, CycleOutputs& out) {
  if (in.reaction == Reaction::backup && state_ != CycleState::backup) {
    enter(CycleState::backup);
  } else if ((in.reaction == Reaction::controlled_stop ||
              in.reaction == Reaction::immediate_stop) &&
             state_ != CycleState::stopping && state_ != CycleState::stopped &&
             state_ != CycleState::backup) {
    enter(CycleState::stopping);
  } else if (in.reaction == Reaction::feed_hold && moving_state()) {
    held_ = state_;
    enter(CycleState::hold);
  }
  out.braking = in.reaction == Reaction::immediate_stop;
  out.drive_off = in.reaction == Reaction::immediate_stop && !in.drive_feedback_ok;
}

// A take-over from the backup lands in stopped with held_ == backup: if the saw is
// cutting, carry on cutting under closed loop; if moving, stop; at rest on the loading
// cam, idle; otherwise stay stopped.
void CarriageCycle::resolve_takeover(const CycleInputs& in, bool still, float standstill_rpm) {
  if (state_ != CycleState::stopped || held_ != CycleState::backup) {
    return;
  }
  held_ = CycleState::idle;
  if (in.cutting_current && in.speed_rpm > standstill_rpm) {
    face_seen_ = true;
    enter(CycleState::cut);
  } else if (!still) {
    enter(CycleState::stopping);
  } else if (in.at_loading) {
    log_loaded_ = false;
    enter(CycleState::idle);
  }
}

void CarriageCycle::step_approach(const CycleInputs& in, const Config& c, CycleOutputs& out) {
  out.direction = Direction::forward;
  // Down to the entry feed before the cam, so that it arrives at the entry feed, not above.
  const Arrival cam{.point_m = c.loading_to_entry_m - c.cam_half_width_m,
                    .final_rpm = entry_rpm(c),
                    .cap_m_min = c.approach_feed_m_min,
                    .settle_m = kSettleM};
  out.target_rpm = arrival_rpm(cam, in.position_m, in.speed_rpm, c);
  if (in.at_entry) {
    face_seen_ = false;
    tail_seen_ = false;
    entry_start_m_ = in.position_m;
    entry_travel_m_ = 0.0F;
    enter(CycleState::entry);
  }
}

void CarriageCycle::step_entry(const CycleInputs& in, const Config& c, CycleOutputs& out) {
  out.direction = Direction::forward;
  // The entry feed, lowered by the 40 ms loop's guard if even it overloads the saw.
  out.target_rpm = control::min(entry_rpm(c), in.cut_feed_rpm);
  if (in.log_face && !face_seen_) {
    face_seen_ = true;
    face_position_m_ = in.position_m;
  }
  entry_travel_m_ = in.position_m - entry_start_m_;
  out.face_missing = !face_seen_ && entry_travel_m_ > kFaceSearchM;
  if (face_seen_) {
    // The entry starts where the plane enters the wood: at the face, or partway along.
    const float wood_m = in.wood_from_m;
    out.cut_position_m = in.position_m - face_position_m_ - c.face_beam_to_blade_m;
    out.cutting = out.cut_position_m >= wood_m;
    out.entry_stalled = out.cut_position_m > wood_m + c.entry_length_m + kEntryGiveUpM;
    // In the air before it at up to the cut's own feed limit, which no stretch of air can
    // make worse than the wood the cut may meet at it, and down to the entry feed before
    // the scanned wood; at the entry feed at once if the saw is loaded already.
    out.in_air = wood_m > 0.0F && !out.cutting && !in.cutting_current;
    if (out.in_air) {
      const Arrival wood{.point_m = wood_m - kAirMarginM,
                         .final_rpm = entry_rpm(c),
                         .cap_m_min = c.max_cut_feed_m_min,
                         .settle_m = kAirSettleM};
      out.target_rpm = arrival_rpm(wood, out.cut_position_m, in.speed_rpm, c);
    }
    step_sliver(in, c, out);
    if (out.cut_position_m >= wood_m + c.entry_length_m && in.estimator_ready) {
      enter(CycleState::cut);
    }
  }
}

// Past the entry of a pass whose plane the scan puts in wood, the estimate not in and the
// load too faint for the entry's batch to count (a sliver: a plane near the bark, whose
// chord is short or grows from nothing on a slow taper): the feed doubles every
// kSliverStepM, up to the approach feed. The load is proportional to the feed, so the
// batch sees the wood sooner; a load under 2.5 % of the setpoint doubled, with what the
// chord grows over kSliverStepM, is a few per cent of it. Once the load counts, the feed
// holds for the batch's rows; a loaded saw takes the entry feed at once. Without a scan a
// faint load may be air where the face says wood (an opening cut), and the wood would be
// met above the entry feed: the entry feed holds.
void CarriageCycle::step_sliver(const CycleInputs& in, const Config& c, CycleOutputs& out) {
  const float wood_m = in.wood_from_m;
  const bool past_entry = in.plane_scanned && out.cut_position_m >= wood_m + c.entry_length_m;
  if (!past_entry || in.estimator_ready || in.cutting_current) {
    sliver_rpm_ = 0.0F;
    return;
  }
  if (!(sliver_rpm_ > 0.0F)) {
    sliver_rpm_ = entry_rpm(c);
    sliver_step_at_m_ = out.cut_position_m;
  }
  if (in.faint_load && out.cut_position_m >= sliver_step_at_m_) {
    sliver_rpm_ =
        control::min(2.0F * sliver_rpm_, rpm_from_m_min(c.approach_feed_m_min, c.feed_per_rpm_m_s));
    sliver_step_at_m_ = out.cut_position_m + kSliverStepM;
  }
  out.sliver = sliver_rpm_ > entry_rpm(c);
  if (out.sliver) {
    out.target_rpm = sliver_rpm_;
  }
}

void CarriageCycle::step_cut(const CycleInputs& in, const Config& c, CycleOutputs& out) {
  out.direction = Direction::forward;
  out.target_rpm = in.cut_feed_rpm;
  out.braking = true;  // the feed backs off at the braking rate; the PID limits it
  // As fast as the drive can, once it is known: a knot gives no time to spare.
  out.braking_m_s2 = in.cut_braking_m_s2;
  out.feed_forward_rpm_per_s_per_a = in.knot_rpm_per_s_per_a;
  out.cutting = true;
  out.cut_position_m = in.position_m - face_position_m_ - c.face_beam_to_blade_m;
  // The tail sensor fires tail_warning_m before the tail leaves the blade. The cut goes
  // on through it, and the braking starts so that the carriage comes to rest
  // kExitOvertravelM past the exit: the board is sawn through, and no further.
  if (in.tail && !tail_seen_) {
    tail_seen_ = true;
    tail_position_m_ = in.position_m;
    stop_at_m_ = tail_position_m_ + c.tail_warning_m + kExitOvertravelM;
  }
  bool stop = false;
  if (tail_seen_) {
    const float v_m_s = control::abs(in.speed_rpm) * c.feed_per_rpm_m_s;
    const float stopping_m =
        v_m_s * v_m_s / (2.0F * c.braking_m_s2) + v_m_s * c.speed_loop_time_constant_s;
    stop = in.position_m + stopping_m >= stop_at_m_;
  }
  // The cross-check: the load current at no-load means the blade is out of the wood. A
  // plane the scan has leaving the wood before the tail ends in air, and the board is
  // through there: the tail sensor has nothing to say, wherever the wood ends, for the
  // scan cannot place that end. Its cone is straight between the ends' widths and a stem
  // is not: a radius a few millimetres off moves the end by that over the taper per
  // metre, which on a slow taper is a metre.
  const bool ends_in_air = in.air_from_m > 0.0F;
  if (stop || in.current_gone) {
    ended_by_tail_ = tail_seen_;
    tail_disagreement_ = !tail_seen_ && !ends_in_air;
    board_length_m_ =
        tail_seen_ ? tail_position_m_ + c.tail_warning_m - face_position_m_ - c.face_beam_to_blade_m
                   : out.cut_position_m;
    ++boards_;
    tail_stop_from_rpm_ = control::abs(in.speed_rpm);
    enter(CycleState::tail_stop);
  }
}

// Ended by the tail sensor, the stop follows a braking profile to stop_at_m_ and creeps
// the last of it, so the board is sawn through whatever the speed loop's lag and the
// feed were: a stop planned once, at the trigger, falls short by that lag, and can leave
// the board uncut (docs/firmware.md). Ended by the current alone, the exit is not known
// and it stops at once.
void CarriageCycle::step_tail_stop(const CycleInputs& in, const Config& c, bool still,
                                   CycleOutputs& out) {
  const float k1 = c.feed_per_rpm_m_s;
  out.direction = Direction::forward;
  out.braking = true;
  out.target_rpm = 0.0F;
  if (ended_by_tail_) {
    const float lag_m = control::abs(in.speed_rpm) * k1 * c.speed_loop_time_constant_s;
    const float to_stop_m = stop_at_m_ - in.position_m - lag_m;
    if (to_stop_m > 0.0F) {
      const float profile = approach_speed_rpm(to_stop_m, rpm_from_m_min(c.creep_feed_m_min, k1),
                                               c.braking_m_s2 / k1, k1);
      out.target_rpm = control::min(tail_stop_from_rpm_, profile);
    }
  }
  if (still && out.target_rpm == 0.0F) {
    enter(CycleState::return_to_entry);
  }
}

void CarriageCycle::step_return(const CycleInputs& in, const Config& c, bool still,
                                CycleOutputs& out) {
  const float k1 = c.feed_per_rpm_m_s;
  const bool to_entry = state_ == CycleState::return_to_entry;
  const float cam_m = to_entry ? c.loading_to_entry_m : 0.0F;
  const bool on_cam = to_entry ? in.at_entry : in.at_loading;
  out.direction = Direction::reverse;
  reaching_cam_ = reaching_cam_ || on_cam;
  if (reaching_cam_) {
    out.target_rpm = 0.0F;
    if (still) {
      if (to_entry) {
        enter(CycleState::set_next_board);
      } else {
        log_loaded_ = false;
        enter(CycleState::idle);
      }
    }
    return;
  }
  // The carriage trails its reference by the speed loop's lag T_N, so that much
  // travel is planned in before the deceleration.
  // The lag of a planned move: the reference prefilter, then the speed loop.
  const float lag_m =
      control::abs(in.speed_rpm) * k1 * (c.speed_reference_filter_s + c.speed_loop_time_constant_s);
  const float to_cam = in.position_m - (cam_m + c.cam_half_width_m) - lag_m;
  const float profile = approach_speed_rpm(to_cam, rpm_from_m_min(c.creep_feed_m_min, k1),
                                           c.acceleration_m_s2 / k1, k1);
  // Where the odometry cannot be trusted (a tachometer fault), the cam is sought at the
  // entry feed, from which the carriage stops within the cam's window.
  const float cap_m_min = in.position_trusted ? c.return_feed_m_min
                                              : control::min(c.entry_feed_m_min, kEntryFeedCapMMin);
  out.target_rpm = -control::min(rpm_from_m_min(cap_m_min, k1), profile);
}

CycleOutputs CarriageCycle::step(const CycleInputs& in, const Config& c, float dt_s) {
  (void)dt_s;
  const bool still = control::abs(in.speed_rpm) < c.standstill_rpm;
  CycleOutputs out;
  react_to_faults(in, out);
  resolve_takeover(in, still, c.standstill_rpm);
  switch (state_) {
    case CycleState::idle:
    case CycleState::set_next_board:
    case CycleState::stopped:
      out.direction = Direction::none;
      break;
    case CycleState::approach:
      step_approach(in, c, out);
      break;
    case CycleState::entry:
      step_entry(in, c, out);
      break;
    case CycleState::cut:
      step_cut(in, c, out);
      break;
    case CycleState::tail_stop:
      step_tail_stop(in, c, still, out);
      break;
    case CycleState::return_to_entry:
    case CycleState::return_to_loading:
      step_return(in, c, still, out);
      break;
    case CycleState::hold:
      out.direction =
          (held_ == CycleState::return_to_entry || held_ == CycleState::return_to_loading)
              ? Direction::reverse
              : Direction::forward;
      out.target_rpm = 0.0F;
      out.cutting = held_ == CycleState::cut || held_ == CycleState::entry;
      break;
    case CycleState::stopping:
      out.direction = in.speed_rpm < -c.standstill_rpm ? Direction::reverse : Direction::forward;
      out.target_rpm = 0.0F;
      if (still) {
        enter(CycleState::stopped);
        out.direction = Direction::none;
      }
      break;
    case CycleState::backup:
      out.computer_in_control = false;
      break;
    case CycleState::count_:
      break;
  }
  return out;
}

}  // namespace firmware

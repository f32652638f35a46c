// The 5 ms tick: inputs, fast protection (supervisor.cpp), the carriage cycle, the direction
// interlock, the speed ramp and PI, and every output. Runs at the highest priority.
#include "control/numeric.hpp"
#include "fast_inputs.hpp"
#include "firmware/firmware.hpp"
#include "supervisor.hpp"

namespace firmware {

namespace {

constexpr float kDt = kSpeedPeriod.as_seconds();
// The tachogenerator's commutator ripple, cycles per turn of the motor (the Z2-52
// drive's; docs/plant.md). The entry's frozen-reading check waits 1.5 of its cycles.
constexpr float kTachRippleCyclesPerRev = 16.0F;

bool active(hal::DigitalInput& input, bool if_unreadable) {
  const auto r = input.state();
  return r.ok() ? r.value == hal::State::active : if_unreadable;
}

// Whole 5 ms ticks in `seconds`, rounded to nearest, at least one.
std::uint32_t ticks_for(float seconds) {
  const float ticks = seconds / kDt;
  if (ticks < 1.0F) {
    return 1U;
  }
  const auto whole = static_cast<std::uint32_t>(ticks);
  return ticks - static_cast<float>(whole) >= 0.5F ? whole + 1U : whole;
}

}  // namespace

Firmware::FastLimits Firmware::fast_limits(const Config& c) {
  FastLimits l;
  l.overcurrent_ticks = ticks_for(c.overcurrent_time_s);
  l.saw_low_ticks = ticks_for(0.2F);
  l.saw_stuck_ticks = ticks_for(c.sensor_stuck_time_s);
  l.tach_lost_ticks = ticks_for(c.tach_lost_time_s);
  // One and a half ripple cycles of the tachogenerator at the entry feed, at least 40 ms.
  const float entry_rpm =
      rpm_from_m_min(control::min(c.entry_feed_m_min, 8.0F), c.feed_per_rpm_m_s);
  l.entry_rpm = entry_rpm;
  const float ripple_period_s = 60.0F / (kTachRippleCyclesPerRev * control::max(entry_rpm, 1.0F));
  l.tach_still_ticks = ticks_for(control::max(0.04F, 1.5F * ripple_period_s));
  l.backwards_ticks = ticks_for(0.1F);
  const float tau = c.speed_reference_filter_s;
  l.prefilter_gain = tau > 0.0F ? 1.0F - control::exp(-kDt / tau) : 1.0F;
  return l;
}

void Firmware::read_inputs(FastInputs& in) {
  in.now_us = io_.clock.now().since_boot().count_us();
  const auto saw = io_.saw_current.read();
  const auto tach = io_.tachometer.read();
  const auto armature = io_.armature_current.read();
  in.adc_ok = saw.ok() && tach.ok() && armature.ok();
  in.saw_counts = saw.value;
  in.tach_counts = tach.value;
  in.armature_counts = armature.value;
  in.saw_current_a = scaling_.saw_current.to_physical(saw.value);
  in.speed_rpm = scaling_.tachometer.to_physical(tach.value);
  in.armature_current_a = scaling_.armature_current.to_physical(armature.value);
  // An unreadable safety input counts as tripped; an unreadable position sensor as off.
  in.emergency_stop = active(io_.emergency_stop, true);
  in.drive_ready = active(io_.drive_ready, false);
  in.at_loading = active(io_.at_loading, false);
  in.at_entry = active(io_.at_entry, false);
  in.log_face = active(io_.log_face, false);
  in.tail = active(io_.tail, false);
  in.forward_limit = active(io_.forward_limit, true);
  in.reverse_limit = active(io_.reverse_limit, true);
}

void Firmware::handle_commands(const FastInputs& in) {
  CommandRequest request{};
  while (commands_.pop(request)) {
    CommandReply reply{request.id, CommandResult::accepted, 0};
    if (request.command == CycleCommand::reset) {
      reply.faults_remaining = faults_.reset();
    } else {
      const bool blocking = faults_.worst() > Reaction::warn;
      reply.result = cycle_.command(request.command, blocking);
      if (request.command == CycleCommand::to_computer && reply.result == CommandResult::accepted) {
        interlock_.adopt(in.speed_rpm, fast_config_.standstill_rpm);
      }
    }
    replies_.push(reply);
  }
}

void Firmware::apply_outputs(const CycleOutputs& out, const FastInputs& in) {
  const Config& c = fast_config_;
  const float k1 = c.feed_per_rpm_m_s;
  if (!out.computer_in_control) {
    // The backup drives. Track it: the ramp sits on the measured speed and the PI on the
    // measured armature current, so a take-over starts exactly where the backup is.
    ramp_.set(in.speed_rpm);
    filtered_reference_rpm_ = in.speed_rpm;
    speed_pi_.initialise(in.armature_current_a, 0.0F);
    interlock_.adopt(in.speed_rpm, c.standstill_rpm);
    io_.computer_select.set_inactive();
    io_.drive_forward.set_inactive();
    io_.drive_reverse.set_inactive();
    io_.drive_reference.write(scaling_.drive_reference.to_counts(0.0F));
    return;
  }
  if (out.drive_off) {
    interlock_.release();
  }
  const auto dirs = interlock_.update(out.drive_off ? Direction::none : out.direction, in.speed_rpm,
                                      c.standstill_rpm, c.direction_dead_time_s, kDt);
  // Speed target only in the engaged direction; otherwise brake towards standstill.
  float target = out.target_rpm;
  if ((target > 0.0F && !dirs.forward) || (target < 0.0F && !dirs.reverse)) {
    target = 0.0F;
  }
  const float accel = c.acceleration_m_s2 / k1;
  const float brake = (out.braking ? c.braking_m_s2 : c.acceleration_m_s2) / k1;
  float reference = ramp_.step(target, accel, brake, kDt);
  if (cycle_.state() == CycleState::entry) {
    // The entry feed limit holds at every tick, not just on average.
    const float cap = rpm_from_m_min(control::min(c.entry_feed_m_min, 8.0F), k1);
    reference = control::min(reference, cap);
    ramp_.set(reference);
  }
  // The prefilter 1/(tau s + 1), tau = tau_n, cancels the PI's zero: the carriage then
  // follows a planned move (approach, entry, returns) without overshoot, so the entry
  // feed limit holds at the carriage and the cams are met. In the cut and the tail stop
  // it is off: the load loop needs the fast reference response (docs/firmware.md).
  const CycleState s = cycle_.state();
  const bool planned_move = s == CycleState::approach || s == CycleState::entry ||
                            s == CycleState::return_to_entry || s == CycleState::return_to_loading;
  filtered_reference_rpm_ =
      planned_move ? filtered_reference_rpm_ +
                         fast_limits_.prefilter_gain * (reference - filtered_reference_rpm_)
                   : reference;
  float current_a = 0.0F;
  if (dirs.forward || dirs.reverse) {
    current_a = speed_pi_.step(filtered_reference_rpm_ - in.speed_rpm);
    window_saturated_ = window_saturated_ || speed_pi_.at_limit();
  } else {
    ramp_.set(0.0F);
    filtered_reference_rpm_ = 0.0F;
    speed_pi_.initialise(0.0F, 0.0F);
  }
  io_.drive_reference.write(scaling_.drive_reference.to_counts(current_a));
  io_.drive_forward.set_state(dirs.forward ? hal::State::active : hal::State::inactive);
  io_.drive_reverse.set_state(dirs.reverse ? hal::State::active : hal::State::inactive);
  io_.computer_select.set_active();
}

void Firmware::publish_sample(const FastInputs& in, const CycleOutputs& out) {
  const int slot = static_cast<int>(ticks_ % kTicksPerWindow);
  building_.samples[slot] = {in.saw_current_a, in.speed_rpm, in.armature_current_a};
  if (slot != kTicksPerWindow - 1) {
    return;
  }
  building_.number = ++window_number_;
  building_.ticks = ticks_;
  building_.time_us = in.now_us;
  building_.state = cycle_.state();
  building_.computer_in_control = out.computer_in_control;
  building_.cutting = out.cutting;
  building_.saturated = window_saturated_;
  building_.position_m = odometry_.position_m();
  building_.cut_position_m = out.cut_position_m;
  building_.speed_reference_rpm = ramp_.value_rpm();
  building_.faults = faults_.latched();
  building_.boards = cycle_.boards_cut();
  building_.last_end_by_tail = cycle_.last_end_by_tail_sensor();
  building_.last_board_length_m = cycle_.last_board_length_m();
  window_box_.write(building_);
  window_saturated_ = false;
}

void Firmware::speed_tick() {
  if (config_box_.sequence() != fast_config_seq_) {
    fast_config_seq_ = config_box_.sequence();
    const PublishedConfig& published = config_box_.view();
    fast_config_ = published.config;
    fast_limits_ = published.fast;
    const float output = speed_pi_.output();
    speed_pi_ = control::IncrementalPi<float>(speed_pi_config(fast_config_));
    speed_pi_.initialise(output, 0.0F);
  }
  FastInputs in{};
  read_inputs(in);
  screen_tachometer(in);
  fast_load_ = load_box_.read();
  const Config& c = fast_config_;
  odometry_.integrate(in.speed_rpm, c.feed_per_rpm_m_s, kDt);
  odometry_.on_cam(in.at_loading, 0.0F, c.cam_half_width_m, in.speed_rpm, c.standstill_rpm);
  odometry_.on_cam(in.at_entry, c.loading_to_entry_m, c.cam_half_width_m, in.speed_rpm,
                   c.standstill_rpm);
  fast_checks(in);
  if (faults_.is_latched(Fault::tachometer)) {
    odometry_.distrust();
  }
  faults_.raise_all(fast_load_.slow_causes & kAllFaults);
  // A 40 ms overrun is counted once per answer that reports it.
  if ((fast_load_.slow_causes & bit(Fault::loop_overrun)) != 0U &&
      fast_load_.window != counted_overrun_window_) {
    counted_overrun_window_ = fast_load_.window;
    ++overruns_;
  }
  const std::uint32_t slow_mask = bit(Fault::estimator_unhealthy) | bit(Fault::link_timeout);
  faults_.set_causes(slow_mask, fast_load_.slow_causes);
  handle_commands(in);

  CycleInputs ci{};
  ci.speed_rpm = in.speed_rpm;
  ci.position_m = odometry_.position_m();
  ci.at_loading = in.at_loading;
  ci.at_entry = in.at_entry;
  ci.log_face = in.log_face;
  ci.tail = in.tail;
  ci.cut_feed_rpm = fast_load_.feed_rpm;
  ci.estimator_ready = fast_load_.estimator_ready;
  ci.current_gone = fast_load_.current_gone;
  ci.cutting_current = fast_load_.cutting_current;
  ci.reaction = faults_.worst();
  ci.position_trusted = odometry_.trusted();
  ci.drive_feedback_ok = !faults_.is_latched(Fault::tachometer) &&
                         !faults_.is_latched(Fault::emergency_stop) &&
                         !faults_.is_latched(Fault::drive_not_ready);
  const CycleState before = cycle_.state();
  const CycleOutputs out = cycle_.step(ci, c, kDt);
  if (out.face_missing) {
    faults_.raise(Fault::log_face_missing);
  }
  if (out.entry_stalled) {
    faults_.raise(Fault::estimator_unhealthy);
  }
  if (before == CycleState::cut && cycle_.state() == CycleState::tail_stop &&
      cycle_.tail_disagreement()) {
    faults_.raise(Fault::tail_sensor_disagree);
  }
  apply_outputs(out, in);
  io_.alarm.set_state(faults_.any() ? hal::State::active : hal::State::inactive);
  publish_sample(in, out);
  status_box_.write({cycle_.state(), out.computer_in_control, odometry_.position_m(), in.speed_rpm,
                     in.saw_current_a, faults_.latched(), cycle_.boards_cut(), overruns_});
  ++ticks_;
}

}  // namespace firmware

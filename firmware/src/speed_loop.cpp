// The 5 ms tick. Runs at the highest priority. Its parts are functions for the reader
// and one for the CPU: each is inlined into tick(), which runs within an instruction
// budget (docs/performance.md).
#include "firmware/speed_loop.hpp"

#include "firmware/timing.hpp"

namespace firmware {
namespace {

constexpr float kDt = kSpeedPeriod.as_seconds();

bool active(hal::DigitalInput& input, bool if_unreadable) {
  const auto r = input.state();
  return r.ok() ? r.value == hal::State::active : if_unreadable;
}

}  // namespace

SpeedLoop::SpeedLoop(const SpeedIo& io, const Scaling& scaling, const Ends& ends)
    : io_(io),
      scaling_(scaling),
      ends_(ends),
      drive_(speed_pi_config(Config{})),
      mains_meter_(scaling.waveform_rate_hz / kNominalMainsHz) {}

void SpeedLoop::safe_outputs() {
  io_.computer_select.set_inactive();
  io_.drive_forward.set_inactive();
  io_.drive_reverse.set_inactive();
  io_.drive_reference.write(scaling_.drive_reference.to_counts(0.0F));
}

// The published configuration, and the limits the background derived from it.
[[gnu::always_inline]] inline void SpeedLoop::take_config() {
  const PublishedConfig& published = ends_.config.view();
  config_ = published.config;
  limits_ = published.fast;
}

void SpeedLoop::start(std::uint32_t boot_faults) {
  take_config();
  config_sequence_ = ends_.config.sequence();
  drive_.configure(speed_pi_config(config_));
  supervisor_.faults().raise_all(boot_faults);
  cycle_.command(CycleCommand::to_backup, false);
}

[[gnu::always_inline]] inline void SpeedLoop::adopt_config() {
  if (!ends_.config.fresh(config_sequence_)) {
    return;
  }
  take_config();
  drive_.reconfigure(speed_pi_config(config_));
}

[[gnu::always_inline]] inline FastInputs SpeedLoop::sense() {
  FastInputs in;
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
  supervisor_.screen_tachometer(in);
  return in;
}

[[gnu::always_inline]] inline void SpeedLoop::supervise(const FastInputs& in) {
  const CheckContext ctx{.state = cycle_.state(),
                         .engaged = drive_.engaged(),
                         .reference_rpm = drive_.reference_rpm(),
                         .store_writes = ends_.store_writes.load(),
                         .load_sequence = ends_.load.sequence()};
  supervisor_.check(in, ctx, config_, limits_);
  if (supervisor_.faults().is_latched(Fault::tachometer)) {
    odometry_.distrust();
  }
  supervisor_.take_slow_causes(load_);
}

[[gnu::always_inline]] inline void SpeedLoop::handle_commands(const FastInputs& in) {
  FaultSet& faults = supervisor_.faults();
  CommandRequest request{};
  while (ends_.commands.pop(request)) {
    CommandReply reply{request.id, CommandResult::accepted, 0};
    if (request.command == CycleCommand::reset) {
      reply.faults_remaining = faults.reset();
    } else if (!admits(pass_, request.command, request.arguments)) {
      reply.result = CommandResult::plane_outside_log;
    } else {
      const bool blocking = faults.worst() > Reaction::warn;
      reply.result = cycle_.command(request.command, blocking);
      if (reply.result == CommandResult::accepted) {
        adopt(pass_, request.command, request.arguments);
      }
      if (request.command == CycleCommand::to_computer && reply.result == CommandResult::accepted) {
        drive_.adopt_motion(in.speed_rpm, config_.standstill_rpm);
      }
    }
    ends_.replies.push(reply);
  }
}

[[gnu::always_inline]] inline CycleOutputs SpeedLoop::step_cycle(const FastInputs& in) {
  FaultSet& faults = supervisor_.faults();
  // Through a knot the carriage brakes at what the drive can do.
  const bool knot = config_.knot_feed_forward && (knot_ceiling_rpm_ > 0.0F || load_.backing_off);
  const CycleInputs ci{.speed_rpm = in.speed_rpm,
                       .position_m = odometry_.position_m(),
                       .at_loading = in.at_loading,
                       .at_entry = in.at_entry,
                       .log_face = in.log_face,
                       .tail = in.tail,
                       .cut_feed_rpm = cut_feed_rpm(),
                       .estimator_ready = load_.estimator_ready,
                       .cut_braking_m_s2 = load_.cut_braking_m_s2,
                       .knot_rpm_per_s_per_a = knot ? load_.drive_rpm_per_s_per_a : 0.0F,
                       .current_gone = load_.current_gone,
                       .cutting_current = load_.cutting_current,
                       .faint_load = load_.faint_load,
                       .reaction = faults.worst(),
                       .drive_feedback_ok = !faults.is_latched(Fault::tachometer) &&
                                            !faults.is_latched(Fault::emergency_stop) &&
                                            !faults.is_latched(Fault::drive_not_ready),
                       .position_trusted = odometry_.trusted(),
                       .wood_from_m = pass_.wood_from_m,
                       .air_from_m = pass_.air_from_m,
                       .plane_scanned = plane_scanned(pass_)};
  const CycleState before = cycle_.state();
  const CycleOutputs out = cycle_.step(ci, config_, kDt);
  if (out.face_missing) {
    faults.raise(Fault::log_face_missing);
  }
  if (out.entry_stalled) {
    faults.raise(Fault::estimator_unhealthy);
  }
  if (before == CycleState::cut && cycle_.state() == CycleState::tail_stop &&
      cycle_.tail_disagreement()) {
    faults.raise(Fault::tail_sensor_disagree);
  }
  return out;
}

// The drive's command onto the pins; in the backup's hands, the select relay first.
[[gnu::always_inline]] inline void SpeedLoop::drive(const CycleOutputs& out, const FastInputs& in) {
  const DriveCommand d =
      drive_.step(out, cycle_.state(), in.speed_rpm, in.armature_current_a, config_, limits_);
  window_saturated_ = window_saturated_ || d.pi_at_limit;
  if (!d.computer_in_control) {
    io_.computer_select.set_inactive();
    io_.drive_forward.set_inactive();
    io_.drive_reverse.set_inactive();
    io_.drive_reference.write(scaling_.drive_reference.to_counts(0.0F));
    return;
  }
  io_.drive_reference.write(scaling_.drive_reference.to_counts(d.current_a));
  io_.drive_forward.set_state(d.forward ? hal::State::active : hal::State::inactive);
  io_.drive_reverse.set_state(d.reverse ? hal::State::active : hal::State::inactive);
  io_.computer_select.set_active();
}

// The sample into the window, and every eighth tick the window to the 40 ms loop; the
// status to the background every tick.
[[gnu::always_inline]] inline void SpeedLoop::publish(const FastInputs& in,
                                                      const CycleOutputs& out) {
  const int slot = static_cast<int>(ticks_ % kTicksPerWindow);
  building_.samples[slot] = {in.saw_current_a, in.speed_rpm, in.armature_current_a};
  const std::uint32_t faults = supervisor_.faults().latched();
  if (slot == kTicksPerWindow - 1) {
    building_.number = ++window_number_;
    building_.ticks = ticks_;
    building_.time_us = in.now_us;
    building_.state = cycle_.state();
    building_.computer_in_control = out.computer_in_control;
    building_.cutting = out.cutting;
    building_.saturated = window_saturated_;
    building_.position_m = odometry_.position_m();
    building_.cut_position_m = out.cut_position_m;
    building_.speed_reference_rpm = drive_.reference_rpm();
    building_.faults = faults;
    const auto cycles = static_cast<float>(control::max(mains_sum_.cycles, std::uint32_t{1}));
    building_.mains = {mains_sum_.current_a / cycles, mains_sum_.active_current_a / cycles,
                       mains_sum_.reactive_current_a / cycles, mains_sum_.cycles};
    mains_sum_ = {};
    building_.boards = cycle_.boards_cut();
    building_.last_end_by_tail = cycle_.last_end_by_tail_sensor();
    building_.last_board_length_m = cycle_.last_board_length_m();
    building_.pass = pass_;
    ends_.window.write(building_);
    window_saturated_ = false;
  }
  ends_.status.write({cycle_.state(), out.computer_in_control, odometry_.position_m(), in.speed_rpm,
                      in.saw_current_a, faults, cycle_.boards_cut(), supervisor_.overruns()});
}

// The carriage's speed as the load measure sees it, for the knot watch (seen_speed.hpp);
// settled at the speed while the watch is off.
[[gnu::always_inline]] inline void SpeedLoop::see_speed(float speed_rpm) {
  const RiseWatchSetting& s = load_.watch;
  if (!s.armed || !in_wood(cycle_.state())) {
    seen_speed_.settle(speed_rpm);
    return;
  }
  seen_speed_.step(speed_rpm, s.load_lag_s, s.transducer_lag_s, kDt);
}

// The waveform converter's samples since the last tick, through the cycle meter; each
// cycle it closes goes into the window's mains record. The tick's samples, with the last
// tick's, are half a cycle for the knot watch (half_cycle_meter.hpp). An overrun lost
// samples, so the cycle under way is dropped, not measured short, and the watch starts
// again.
[[gnu::always_inline]] inline void SpeedLoop::meter_mains() {
  if (io_.waveform == nullptr) {
    return;
  }
  hal::WaveformSample samples[kWaveformSamplesPerTick];
  const auto got = io_.waveform->read(samples, kWaveformSamplesPerTick);
  if (!got.ok()) {
    mains_meter_.restart();
    half_cycle_.reset();
    rise_watch_.reset();
    if (!load_.watch.transducer) {
      hard_wood_ceiling_rpm_ = 0.0F;
    }
    return;
  }
  identification::TickSums<float> sums{0.0F, static_cast<std::uint32_t>(got.value)};
  const float offset_a = mains_meter_.current_offset_a();
  for (std::size_t i = 0; i < got.value; ++i) {
    const float current_a = scaling_.phase_current.to_physical(samples[i].current);
    sums.current_sq_a2 += (current_a - offset_a) * (current_a - offset_a);
    if (mains_meter_.add(current_a, scaling_.phase_voltage.to_physical(samples[i].voltage))) {
      const auto& c = mains_meter_.cycle();
      mains_sum_.current_a += c.current_rms_a;
      mains_sum_.active_current_a += c.active_current_a;
      mains_sum_.reactive_current_a += c.reactive_current_a;
      ++mains_sum_.cycles;
    }
  }
  watch_half_cycle(sums);
}

// Each tick's half cycle to the knot watch, with the carriage's speed as the measure sees
// it (the watch's pairs take its mean over the two). A knot is taken when two ticks in a
// row see it: one value rests on 20 samples, and their noise through the lag's derivative
// (times T_j / 5 ms) is of the margin's order on the noisier saws (docs/bench.md).
[[gnu::always_inline]] inline void SpeedLoop::watch_half_cycle(
    const identification::TickSums<float>& sums) {
  const float mean_sq_a2 = half_cycle_.step(sums);
  if (!watching(false) || !(mean_sq_a2 > 0.0F)) {
    rise_watch_.reset();
    rise_seen_ = false;
    return;
  }
  const float rms_a = control::sqrt(mean_sq_a2);
  const float ceiling_rpm = rise_watch_.step(watch_input(rms_a, seen_speed_.rpm(), kDt));
  const bool confirmed = ceiling_rpm > 0.0F && rise_seen_;
  rise_seen_ = ceiling_rpm > 0.0F;
  take_watch(confirmed ? ceiling_rpm : 0.0F, rise_watch_.wood_gain_a_per_rpm());
}

// On a measure through the transducer the watch takes its 5 ms samples.
[[gnu::always_inline]] inline void SpeedLoop::watch_transducer(const FastInputs& in) {
  if (!watching(true)) {
    sample_watch_.reset();
    return;
  }
  constexpr float kBlockS = static_cast<float>(kTicksPerMainsCycle) * kDt;
  const auto w = watch_input(in.saw_current_a, seen_speed_.rpm(), kBlockS);
  const float ceiling_rpm = sample_watch_.step(w);
  take_watch(ceiling_rpm, sample_watch_.wood_gain_a_per_rpm());
}

// The watch on this path is armed and in the wood; else its ceilings go.
[[gnu::always_inline]] inline bool SpeedLoop::watching(bool transducer) {
  const RiseWatchSetting& s = load_.watch;
  if (s.armed && in_wood(cycle_.state()) && s.transducer == transducer) {
    return true;
  }
  if (s.transducer == transducer) {
    hard_wood_ceiling_rpm_ = 0.0F;
  }
  return false;
}

// A cycle's or a sample's current for the watch, in the 40 ms loop's measure and with its
// setpoint, K_j and the lag the measure shows.
[[gnu::always_inline]] inline control::RiseWatchInput<float> SpeedLoop::watch_input(
    float current_a, float seen_rpm, float cycle_s) const {
  const RiseWatchSetting& s = load_.watch;
  return {identification::load_from_current_a(current_a, s.measure),
          seen_rpm,
          seen_speed_.rpm(),
          cycle_s,
          s.setpoint_a,
          s.kj_a_per_rpm,
          s.load_lag_s + s.transducer_lag_s,
          s.margin};
}

// A knot seen by the watch holds the cut's feed under its ceiling until the 40 ms loop
// has answered the window those samples are in: its back-off then has them too, and
// takes the feed from there.
[[gnu::always_inline]] inline void SpeedLoop::take_watch(float ceiling_rpm, float gain) {
  const RiseWatchSetting& s = load_.watch;
  // The first ceiling stands until the answer: later cycles of the same knot come while
  // the carriage brakes, so their speed is not the one that raised the load.
  if (ceiling_rpm > 0.0F && !(knot_ceiling_rpm_ > 0.0F)) {
    knot_ceiling_rpm_ = ceiling_rpm;
    ceiling_until_window_ = window_number_ + 1U;
  }
  // While the 40 ms loop backs off, its estimate may be frozen (the drive at its limit
  // while braking) at the wood before the knot, and it comes back to the feed that wood
  // allows as soon as its windows' load falls. Where the watch says the wood in the
  // blade is still harder than that by twice the margin, a hard band and not a knot,
  // the feed stays at what the watch's gain allows.
  hard_wood_ceiling_rpm_ = load_.backing_off && gain > (1.0F + 2.0F * s.margin) * s.kj_a_per_rpm
                               ? s.setpoint_a / gain
                               : 0.0F;
}

[[gnu::always_inline]] inline float SpeedLoop::cut_feed_rpm() {
  const bool answered = static_cast<std::int32_t>(load_.window - ceiling_until_window_) >= 0;
  if (knot_ceiling_rpm_ > 0.0F && !answered && in_wood(cycle_.state())) {
    // Never under the cut's floor, which the PID and the back-off keep too.
    const float floor_rpm = rpm_from_m_min(config_.min_cut_feed_m_min, config_.feed_per_rpm_m_s);
    return control::min(load_.feed_rpm, control::max(knot_ceiling_rpm_, floor_rpm));
  }
  knot_ceiling_rpm_ = 0.0F;
  if (hard_wood_ceiling_rpm_ > 0.0F && load_.backing_off && cycle_.state() == CycleState::cut) {
    // It holds the feed from rising; the braking stays the back-off's.
    return control::min(load_.feed_rpm,
                        control::max(hard_wood_ceiling_rpm_, drive_.reference_rpm()));
  }
  return load_.feed_rpm;
}

void SpeedLoop::tick() {
  adopt_config();
  const FastInputs in = sense();
  load_ = ends_.load.read();
  see_speed(in.speed_rpm);
  meter_mains();
  watch_transducer(in);
  odometry_.integrate(in.speed_rpm, config_.feed_per_rpm_m_s, kDt);
  odometry_.on_cam(in.at_loading, 0.0F, config_.cam_half_width_m, in.speed_rpm,
                   config_.standstill_rpm);
  odometry_.on_cam(in.at_entry, config_.loading_to_entry_m, config_.cam_half_width_m, in.speed_rpm,
                   config_.standstill_rpm);
  supervise(in);
  handle_commands(in);
  const CycleOutputs out = step_cycle(in);
  drive(out, in);
  io_.alarm.set_state(supervisor_.faults().any() ? hal::State::active : hal::State::inactive);
  publish(in, out);
  ++ticks_;
}

}  // namespace firmware

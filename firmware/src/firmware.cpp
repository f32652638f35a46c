// Construction and start-up of the firmware.
#include "firmware/firmware.hpp"

namespace firmware {
namespace {

constexpr hal::Duration kWatchdogTimeout = hal::Duration::milliseconds(100);

void on_speed_timer(void* self) {
  static_cast<Firmware*>(self)->speed_tick();
}
void on_load_timer(void* self) {
  static_cast<Firmware*>(self)->load_tick();
}

}  // namespace

control::PiConfig<float> speed_pi_config(const Config& c) {
  return {c.speed_pi_gain_a_per_rpm,
          c.speed_pi_integral_time_s,
          kSpeedPeriod.as_seconds(),
          {-c.armature_current_limit_a, c.armature_current_limit_a}};
}

Firmware::Firmware(const Io& io, const Scaling& scaling, ProductionLog& production_log)
    : speed_pi_(speed_pi_config(Config{})),
      load_pid_({0.0F, 1.0F}),
      storage_(io.store),
      io_(io),
      scaling_(scaling),
      production_log_(production_log) {}

hal::Status Firmware::start() {
  // Safe outputs first: backup selected, drive off, reference at zero.
  io_.computer_select.set_inactive();
  io_.drive_forward.set_inactive();
  io_.drive_reverse.set_inactive();
  io_.drive_reference.write(scaling_.drive_reference.to_counts(0.0F));

  const LoadResult loaded = storage_.load();
  boot_store_ = loaded.outcome;
  bg_config_ = loaded.outcome == StoreOutcome::loaded ? loaded.config : Config{};
  if (loaded.outcome == StoreOutcome::corrupt || loaded.outcome == StoreOutcome::unavailable) {
    faults_.raise(Fault::parameters_defaulted);
  }
  if (loaded.other_copy_damaged) {
    faults_.raise(Fault::parameter_copy_damaged);  // no silent loss of redundancy
  }
  if (tuners_[0].configure(tuner_config(bg_config_)) != control::TunerError::none) {
    bg_config_ = Config{};
    faults_.raise(Fault::parameters_defaulted);
    tuners_[0].configure(tuner_config(bg_config_));
  }
  active_tuner_.store(0, std::memory_order_release);
  publish_config();
  fast_config_ = bg_config_;
  fast_limits_ = fast_limits(fast_config_);
  fast_config_seq_ = config_box_.sequence();
  speed_pi_ = control::IncrementalPi<float>(speed_pi_config(fast_config_));
  load_config_ = bg_config_;
  load_config_seq_ = config_box_.sequence();
  no_load_current_a_ = bg_config_.no_load_current_a;
  // The controller wakes up with the backup in charge; COMPUTER takes over bumplessly.
  cycle_.command(CycleCommand::to_backup, false);
  load_box_.publish({0.0F, false, false, false, 0U, 0U});

  hal::Status result = io_.watchdog.start(kWatchdogTimeout);
  if (result == hal::Status::ok) {
    result = io_.speed_timer.start(kSpeedPeriod, {on_speed_timer, this});
  }
  if (result == hal::Status::ok) {
    result = io_.load_timer.start(kLoadPeriod, {on_load_timer, this});
  }
  return result;
}

}  // namespace firmware

// The 5 ms context: the timer interrupt of the highest priority, and everything it owns.
// Each tick reads the inputs, supervises them (supervisor.hpp), carries out the
// operator's commands, steps the carriage cycle, runs the drive (drive_control.hpp) and
// writes every output; every eighth tick it publishes the window of samples the 40 ms
// loop works from.
#pragma once

#include <cstdint>

#include "control/load_rise_watch.hpp"
#include "control/seen_speed.hpp"
#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/derived_config.hpp"
#include "firmware/drive_control.hpp"
#include "firmware/fast_inputs.hpp"
#include "firmware/io.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/motion.hpp"
#include "firmware/pass_geometry.hpp"
#include "firmware/supervisor.hpp"
#include "firmware/timing.hpp"
#include "identification/cycle_meter.hpp"
#include "identification/half_cycle_meter.hpp"

namespace firmware {

class SpeedLoop {
 public:
  // The mailbox ends this context uses, and nothing else.
  struct Ends {
    DoubleBuffer<PublishedConfig>::Reader config;
    DoubleBuffer<LoadOutput>::Reader load;
    SeqLock<TickWindow>::Writer window;
    SeqLock<FastStatus>::Writer status;
    Queue<CommandRequest, 8>::Consumer commands;
    Queue<CommandReply, 8>::Producer replies;
    Signal<std::uint32_t>::Reader store_writes;
  };

  SpeedLoop(const SpeedIo& io, const Scaling& scaling, const Ends& ends);

  // Before the timers start: the outputs safe (backup selected, drive off, reference at
  // zero current).
  void safe_outputs();
  // The published configuration adopted, the start-up faults latched, and the backup in
  // charge, as the outputs come out of reset; COMPUTER takes over bumplessly.
  void start(std::uint32_t boot_faults);
  void tick();

 private:
  void take_config();
  void adopt_config();
  FastInputs sense();
  void supervise(const FastInputs& in);
  void handle_commands(const FastInputs& in);
  CycleOutputs step_cycle(const FastInputs& in);
  void drive(const CycleOutputs& out, const FastInputs& in);
  void publish(const FastInputs& in, const CycleOutputs& out);
  void see_speed(float speed_rpm);
  void meter_mains();
  void watch_transducer(const FastInputs& in);
  void watch_half_cycle(const identification::TickSums<float>& sums);
  bool watching(bool transducer);
  control::RiseWatchInput<float> watch_input(float current_a, float seen_rpm, float cycle_s) const;
  void take_watch(float ceiling_rpm, float gain);
  float cut_feed_rpm();

  SpeedIo io_;
  Scaling scaling_;
  Ends ends_;
  Config config_{};
  FastLimits limits_{};
  std::uint32_t config_sequence_ = 0;
  LoadOutput load_{};  // the 40 ms loop's last answer
  FastSupervisor supervisor_{};
  CarriageCycle cycle_{};
  PassGeometry pass_{};  // of the log and the pass the cycle is in
  Odometry odometry_{};
  DriveControl drive_;
  std::uint32_t ticks_ = 0;
  TickWindow building_{};  // the window being filled
  identification::CycleMeter<float> mains_meter_;
  MainsWindow mains_sum_{};  // the cycles closed in the window being filled
  identification::HalfCycleMeter<float> half_cycle_{};
  control::LoadRiseWatch<float> rise_watch_{};  // on the half cycles
  float knot_ceiling_rpm_ = 0.0F;               // 0: none
  std::uint32_t ceiling_until_window_ = 0;      // held until the 40 ms loop answers this window
  float hard_wood_ceiling_rpm_ = 0.0F;          // 0: none
  control::SeenSpeed<float> seen_speed_{};
  control::SampleRiseWatch<float, kTicksPerMainsCycle> sample_watch_{};
  std::uint32_t window_number_ = 0;
  bool window_saturated_ = false;
  bool rise_seen_ = false;  // the last half cycle saw a knot
};

}  // namespace firmware

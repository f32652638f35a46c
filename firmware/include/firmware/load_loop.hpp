// The 40 ms context: the timer interrupt below the 5 ms one, and everything it owns.
// Each tick takes the window of eight 5 ms samples, tracks the no-load current,
// identifies K_j, retunes and steps the load-current PID (FeedControl), supervises
// identification, tuning, the link and both loops' deadlines, keeps the board's
// statistics, keeps the saw motor's overload protection (motor_protection.hpp), sends
// telemetry and feeds the watchdog.
#pragma once

#include <cstdint>

#include "control/incremental_pid.hpp"
#include "control/load_back_off.hpp"
#include "control/seen_speed.hpp"
#include "control/self_tuner.hpp"
#include "firmware/config.hpp"
#include "firmware/io.hpp"
#include "firmware/load_meter.hpp"
#include "firmware/machine_identifier.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/motor_protection.hpp"
#include "firmware/records.hpp"
#include "firmware/supervisor.hpp"
#include "identification/kj_estimator.hpp"

namespace firmware {

// What the 40 ms loop knows of the window it works on.
struct LoadSample {
  CycleState state;
  CycleState previous;   // the state of the window before
  float load_current_a;  // I_A: the load measure of the window's mean saw current
  float speed_rpm;       // the mean tachometer speed over the window
  float setpoint_a;      // the operator's setpoint in that measure, after the override
  float load_lag_s;      // T_j as identified (machine_identifier.hpp)
  bool lagging_measure;  // through the transducer's response, not the waveform path's cycles
  float seen_rpm;        // the mean speed through the measure's lags
};

// Identification and control: the K_j estimator (batch start, then forgetting-factor
// RLS), the self-tuner and the incremental load-current PID, and the entry guard.
class FeedControl {
 public:
  // Until the first cut sets them, the PID's limits are a placeholder band.
  FeedControl() : pid_(control::OutputLimits<float>{0.0F, 1.0F}) {}

  // The feed for the 5 ms loop: the PID's in the cut, the entry guard's in the entry,
  // and in every other state the reference the 5 ms loop has (so a cut starts from it).
  void step(const TickWindow& w, const LoadSample& s, const Config& c,
            control::SelfTuner<float>& tuner);
  void set_limits(const Config& c);

  float feed_rpm() const { return feed_rpm_; }
  bool estimate_invalid() const { return estimate_invalid_; }
  bool backing_off() const { return back_off_.active(); }
  // The gullet limit ahead of the blade as of the last step; 0: none.
  float gullet_limit_rpm() const { return gullet_rpm_; }
  const identification::KjEstimator<float>& estimator() const { return estimator_; }
  const control::PidCoefficients<float>& coefficients() const { return coefficients_; }

 private:
  void step_cut(const TickWindow& w, const LoadSample& s, const Config& c, float estimate,
                float kj_before, control::SelfTuner<float>& tuner);
  void step_entry(const LoadSample& s, const Config& c, float estimate);
  control::OutputLimits<float> cut_limits(const Config& c) const;
  void back_off(const LoadSample& s, const Config& c, float error, float kj_before, float kj);
  void first_rise(const LoadSample& s, const Config& c, float error, float kj);
  bool excited_in_wood(const TickWindow& w, const LoadSample& s);

  identification::KjEstimator<float> estimator_{};
  control::IncrementalPid<float> pid_;
  control::PidCoefficients<float> coefficients_{0.0F, 0.0F, 0.0F};
  float feed_rpm_ = 0.0F;
  float gullet_rpm_ = 0.0F;
  bool estimate_invalid_ = false;  // the last K_j estimate was not a positive number
  bool first_rise_ = false;        // the cut's load has not yet come up to the setpoint
  control::LoadBackOff<float> back_off_{};
  std::uint32_t entry_windows_in_wood_ = 0;
  float entry_previous_load_a_ = 0.0F;  // the entry guard's last window
};

// One record per board cut: from the windows of its cut, sent when its tail stop begins.
class BoardTracker {
 public:
  // The record of a board just finished, or nothing (false).
  bool track(const TickWindow& w, const LoadSample& s, const Config& c, float kj,
             BoardRecord& finished);

 private:
  BoardRecord board_{};
  std::uint32_t windows_ = 0;
  float feed_sum_ = 0.0F;
  float current_sum_ = 0.0F;
  float kj_sum_ = 0.0F;
};

class LoadLoop {
 public:
  struct Ends {
    DoubleBuffer<PublishedConfig>::Reader config;
    SeqLock<TickWindow>::Reader window;
    DoubleBuffer<LoadOutput>::Writer load;
    Queue<TelemetryRecord, 16>::Producer telemetry;
    Queue<BoardRecord, 4>::Producer boards;
    TunerBank::User tuner;
    Signal<std::uint32_t>::Reader link_activity_ms;
    Signal<bool>::Reader remote_control;
    Signal<std::uint32_t>::Reader store_writes;
  };

  LoadLoop(const LoadIo& io, const Ends& ends);

  // The published configuration adopted, the no-load current at its configured value,
  // and a first answer for the 5 ms loop: no feed, nothing seen.
  void start();
  void tick();

 private:
  void adopt_config();
  LoadOutput answer(const TickWindow& w, const LoadSample& s, std::uint32_t causes);
  std::uint32_t supervise(const TickWindow& w, const LoadSample& s, float mean_square_a2);
  void publish_telemetry(const TickWindow& w, float load_current_a);
  float see_speed(const TickWindow& w, const LoadSample& s);

  LoadIo io_;
  Ends ends_;
  Config config_{};
  std::uint32_t config_sequence_ = 0;
  LoadDeadlines deadlines_{};
  FeedControl feed_{};
  BoardTracker board_{};
  LoadMeter meter_{};
  MachineIdentifier machine_{};
  MotorProtection protection_{};
  // The last window's measure; its setpoint is before the override.
  LoadMeter::Reading reading_{};
  control::SeenSpeed<float> seen_speed_{};
  CycleState previous_state_ = CycleState::idle;
  std::uint32_t low_current_windows_ = 0;
  bool current_seen_in_cut_ = false;  // the load current has built up since the cut (re)started
};

}  // namespace firmware

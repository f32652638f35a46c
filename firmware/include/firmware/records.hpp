// The records that pass between the firmware's contexts (mailboxes.hpp carries them).
#pragma once

#include <cstdint>

#include "firmware/cycle.hpp"
#include "firmware/pass_geometry.hpp"
#include "firmware/timing.hpp"
#include "identification/load_measure.hpp"

namespace firmware {

struct TickSample {
  float saw_current_a;  // total, with the no-load current
  float speed_rpm;
  float armature_current_a;
};

// The mains cycles the waveform path closed in a window, averaged (cycles = 0: none, the
// waveform is lost or the board has none).
struct MainsWindow {
  float current_a;
  float active_current_a;
  float reactive_current_a;
  std::uint32_t cycles;
};

// What the 5 ms loop saw over the last 40 ms, published when its eighth tick completes.
struct TickWindow {
  TickSample samples[kTicksPerWindow];
  MainsWindow mains;
  std::uint32_t number;  // counts windows; a jump means the 40 ms loop missed one
  std::uint32_t ticks;   // 5 ms ticks since start
  std::int64_t time_us;
  CycleState state;
  bool computer_in_control;
  bool cutting;
  bool saturated;  // the speed PI sat on its current limit in this window
  float position_m;
  float cut_position_m;
  float speed_reference_rpm;
  std::uint32_t faults;
  std::uint32_t boards;
  bool last_end_by_tail;  // the last cut ended on the tail sensor (not the current)
  float last_board_length_m;
  PassGeometry pass;  // as of the command that began this pass
};

// The 5 ms loop's state as of its last tick, for the operator link.
struct FastStatus {
  CycleState state;
  bool computer_in_control;
  float position_m;
  float speed_rpm;
  float saw_current_a;
  std::uint32_t faults;
  std::uint32_t boards;
  std::uint32_t overruns;  // missed deadlines of either loop since start
};

// What the 5 ms loop's knot watch (control/load_rise_watch.hpp) needs of the 40 ms
// loop, in its load measure; armed only in the entry and the cut, with the back-off on and
// a valid estimate. On the waveform measure it watches the mains cycles; on a measure through
// the transducer, the transducer's 5 ms samples a cycle's worth at a time, and its lag is
// the load's and the transducer's in series.
struct RiseWatchSetting {
  bool armed;
  bool transducer;                                  // the 5 ms samples, not the cycles
  identification::LoadMeasureTerms<float> measure;  // the cycle RMS current to the load
  float setpoint_a;                                 // after the override
  float kj_a_per_rpm;
  float load_lag_s;        // T_j
  float transducer_lag_s;  // the transducer's, in series with it: 0 on the waveform path
  float margin;
};

// The 40 ms loop's answer to the 5 ms loop.
struct LoadOutput {
  float feed_rpm;
  bool estimator_ready;
  bool current_gone;            // at no-load for a while in the cut: the tail cross-check
  bool cutting_current;         // the saw is loaded (for a take-over from the backup)
  bool faint_load;              // too little for the entry's batch to count it as wood
  bool backing_off;             // the fast back-off has the feed
  std::uint32_t slow_causes;    // faults the 40 ms loop sees present
  std::uint32_t window;         // the window it answered
  float cut_braking_m_s2;       // what the drive can brake, as identified (0: not yet)
  float drive_rpm_per_s_per_a;  // the carriage's acceleration per armature amp (0: not yet)
  RiseWatchSetting watch;
};

struct TelemetryRecord {
  std::int64_t time_us;
  CycleState state;
  float position_m;
  float feed_m_min;
  float load_current_a;  // I_A, mean over the 40 ms
  float setpoint_a;      // effective, after the override
  float kj_a_per_rpm;
  float p0, p1, p2;
  std::uint32_t faults;
  float no_load_current_a;  // as tracked
  std::uint8_t measure;     // identification::LoadMeasure in use
  float load_lag_s;         // T_j as identified (machine_identifier.hpp)
  float speed_lag_s;        // T_N as identified
  float gullet_feed_m_min;  // the gullet limit ahead of the blade; 0: none (no height, off)
};

struct BoardRecord {
  std::uint32_t number;
  float length_m;
  float cut_time_s;
  float mean_feed_m_min;
  float min_feed_m_min;
  float peak_current_a;
  float mean_current_a;
  float mean_kj_a_per_rpm;
  float max_kj_a_per_rpm;
  std::uint32_t faults;
};

struct CommandRequest {
  std::uint32_t id;
  CycleCommand command;
  CycleArguments arguments;
};

struct CommandReply {
  std::uint32_t id;
  CommandResult result;
  std::uint32_t faults_remaining;  // after a reset
};

}  // namespace firmware

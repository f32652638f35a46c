// Shared by the fault matrix's case files: budgets and the reaction each phase shows.
#pragma once

#include <vector>

#include "bench/fault_matrix.hpp"

namespace bench::cases {

using firmware::Fault;
using Expect = Observed;
using Sensor = board::sim::SimAnalogInput& (board::sim::SimBoard::*)();

inline constexpr double kPeriodMs = 5.0;
inline const firmware::Config kDefaults{};

inline double ms(float seconds) {
  return static_cast<double>(seconds) * 1000.0;
}
// The reaction's budget after the cause has been seen for `detect_ms`.
inline double budget(Fault f, double detect_ms = 0.0) {
  return detect_ms + firmware::info(f).latency_periods * kPeriodMs + kPeriodMs;
}
inline bool moving(Phase p) {
  return p != Phase::idle && p != Phase::backup;
}

// A stop as the phase shows it: at rest a stop, in motion without speed feedback the
// drive goes off, and in the backup the fault is latched while the backup drives on.
inline Expect stop_kind(Phase p, bool drive_off) {
  if (p == Phase::backup) {
    return Expect::backup;
  }
  return drive_off && moving(p) ? Expect::drive_off : Expect::stop;
}

void add_sensor_cases(std::vector<FaultCase>& cases);
void add_machine_cases(std::vector<FaultCase>& cases);
void add_link_and_loop_cases(std::vector<FaultCase>& cases);
void add_store_cases(std::vector<FaultCase>& cases);

}  // namespace bench::cases

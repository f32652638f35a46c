// One bench run: a scenario's log through the firmware on the virtual sawmill, set up
// over the operator link the way a user would, from START to the return after the tail
// stop, with its trace and metrics.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bench/metrics.hpp"
#include "bench/qemu_saw.hpp"
#include "plant_sim/scenario.hpp"
#include "rig/virtual_saw.hpp"

namespace bench {

enum class Controller { self_tuning, fixed_pid, constant_feed, paper_literal };

std::optional<Controller> parse_controller(std::string_view name);
const char* name(Controller c);
inline constexpr Controller kControllers[] = {Controller::self_tuning, Controller::fixed_pid,
                                              Controller::constant_feed, Controller::paper_literal};

// One row per 40 ms tick: the firmware's telemetry and the plant's true values then.
struct TraceRow {
  double time_s;
  std::string state;
  double position_m, feed_m_min, load_current_a, setpoint_a, kj_estimate_a_per_rpm;
  double p0, p1, p2;
  std::uint32_t faults;
  double no_load_current_a;  // as the firmware tracks it (0 from a firmware without it)
  int measure;               // the load measure it used
  double load_lag_s;         // T_j and T_N as it identified them (0 from one without)
  double speed_lag_s;
  double true_x_m, true_feed_m_min, true_load_current_a, true_kj_a_per_rpm;
  double oracle_feed_m_min;  // the physical limit's feed at true_x_m (0 outside the log)
};

// Instructions per interrupt on the qemu target, over the whole run.
struct LoopCosts {
  bool measured = false;
  int icount_shift = 0;
  std::size_t speed_ticks = 0, load_ticks = 0;
  double speed_mean = 0.0, speed_worst = 0.0;  // instructions
  double load_mean = 0.0, load_worst = 0.0;
  // Where each worst case happened: the tick's time since boot and the cycle state.
  double speed_worst_at_s = 0.0, load_worst_at_s = 0.0;
  std::string speed_worst_state, load_worst_state;
};
LoopCosts summarise_costs(const TickCosts& costs, int icount_shift);

// How the constant-feed controller's feed was found (docs/bench.md): each trial is a
// whole run of the log at one feed, from the first guess within [low, high].
struct ConstantFeedSearch {
  int trials = 0;      // 0: no search (another controller, or the feed was --set)
  bool found = false;  // a feed passed; if not, the run is the one at low_m_min
  double guess_m_min = 0.0, low_m_min = 0.0, high_m_min = 0.0;
  double sim_time_s = 0.0, wall_time_s = 0.0;  // of every trial together
};

struct RunResult {
  std::string error;      // a set-up failure; empty when the run happened
  bool returned = false;  // the cycle came back to the entry point after the tail stop
  Metrics metrics;
  RunLimits limits{};                // the firmware's, once every setting is in
  double constant_feed_m_min = 0.0;  // the constant-feed controller's feed
  ConstantFeedSearch search;         // constant-feed only
  std::vector<std::string> faults;   // latched at the end
  // What the firmware identified of the saw, against the plant's truth, at the end of
  // the cut (its last telemetry line there).
  double identified_no_load_current_a = 0.0;
  double true_no_load_current_a = 0.0;
  double identified_load_lag_s = 0.0;  // T_j: the saw's, at the rating
  double true_load_lag_s = 0.0;
  double true_entry_lag_s = 0.0;        // the saw's lag for the entry's step (speed_lag_truth.hpp)
  double identified_speed_lag_s = 0.0;  // T_N: the closed speed loop's 63 % time
  double true_speed_lag_s = 0.0;
  // The entry's batch K_j (the estimator's first), and the plant's true gain in the
  // firmware's measure at the operating point (the current limit) where it was taken.
  double entry_batch_kj_a_per_rpm = 0.0;
  double entry_true_kj_a_per_rpm = 0.0;
  // The causal floor's run on this log and machine (causal_floor.hpp), for every run
  // that got through its set-up; the late floors only for a run that keeps its trace.
  bool floor_computed = false;
  Metrics floor;
  // The same floor with its detection later, at kLateFloorDelaysS: where a controller
  // whose measure must wait (a mains cycle, a window, a transducer's response) stands.
  std::vector<Metrics> late_floors;
  // And each of those with the carriage speeding up no faster than the firmware's
  // acceleration_m_s2, which its cut keeps to (braking stays the drive's): read with the
  // firmware's other values before the run, and the lower of it and the drive's.
  double operator_acceleration_m_s2 = 0.0;
  std::vector<Metrics> operator_floors;
  // From a whole log's second pass, with a trace: the preview floor with each of
  // kPreviewPlans (preview_floor.hpp), remembering the pass before.
  std::vector<Metrics> preview_floors;
  bool stopping_fault = false;  // one of them stops the cut (not a warning)
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::vector<TraceRow> trace;
  LoopCosts costs;       // qemu target only
  TickCosts tick_costs;  // qemu target only: every tick's cost, for costs.csv
  // Every line sent on the operator link and every reply, telemetry left out (link.log).
  std::vector<rig::LinkLine> link_log;
};

// Whether a run took the log through: the cycle returned, and no fault stopped it.
bool completed_without_stop(const RunResult& r);

// `settings` are extra operator-link lines (e.g. "SET control_weight 0.2"), sent after the
// controller's own, but for the constant-feed controller's feed: that is chosen from the
// limits they leave, so it is set after them (unless they set monitor_feed_m_min
// themselves, which then is the feed, and there is no search).
// keep_trace keeps the trace and the link log (a population keeps neither).
// On the qemu target a broken PIL link ends the run with `error` set.
RunResult run_scenario(const plant_sim::Scenario& scenario, Controller controller,
                       bool keep_trace = true, const std::vector<std::string>& settings = {},
                       const Target& target = {});

// Every pass of the scenario's log (one for a single-pass scenario), the firmware set up
// once and each pass after the first started with NEXT from the setworks' new plane; up to
// the first pass that did not come back. The last pass's result holds the link log. Not
// for the constant-feed controller, whose feed is searched over whole runs.
std::vector<RunResult> run_passes(const plant_sim::Scenario& scenario, Controller controller,
                                  bool keep_trace = true,
                                  const std::vector<std::string>& settings = {},
                                  const Target& target = {});

}  // namespace bench

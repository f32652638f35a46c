// The bench's figures of merit (docs/bench.md defines each), computed from a trace of
// the plant's true state at every simulated millisecond.
#pragma once

#include <optional>
#include <vector>

#include "bench/knot_metrics.hpp"
#include "plant_sim/log_profile.hpp"

namespace bench {

// Carriage speed per DC motor rpm: K1 = 0.098 cm/s per rpm.
inline constexpr double kFeedPerRpmMS = 0.098e-2;

struct Sample {
  double time_s;
  double x_m;             // how far the blade is into the log
  double load_current_a;  // true I_A: the stator current over the saw's true I0
  double feed_m_s;        // true carriage speed
  double kj_true_a_per_rpm;
  double kj_estimate_a_per_rpm;  // the firmware's, from its telemetry
};

// The firmware's values in the run, and the saw's limit.
struct RunLimits {
  double entry_speed_m_min;
  double entry_length_m;
  double max_feed_m_min;
  double current_limit_a;  // over the saw's true no-load current, in stator amperes
  // The same limit as the cut's load K_j n in the scenario's amperes, which the oracle
  // holds: the two differ wherever the motor's current is not linear in its load. Zero
  // means equal (the in-model saw).
  double cut_limit_a = 0.0;
  // The plant's blade, whose gullets bound the oracle's feed as they bound the saw's;
  // none: the gullets never fill.
  std::optional<plant_sim::BladeSpec> blade = std::nullopt;

  // The saw's true load lag, T_j, for the knots' tails (knot_metrics.hpp); the bench's to
  // judge with, never the firmware's to know.
  double load_lag_s = 0.0;

  double oracle_limit_a() const { return cut_limit_a > 0.0 ? cut_limit_a : current_limit_a; }
};

struct Metrics {
  bool cut_complete = false;  // the blade went from x = 0 to x = length
  double cut_time_s = 0.0;
  double oracle_cut_time_s = 0.0;
  double throughput_ratio = 0.0;
  double current_rms_error_a = 0.0;
  double current_peak_a = 0.0;
  double overcurrent_a_s = 0.0;
  double kj_rms_rel_error = 0.0;
  double mean_feed_m_min = 0.0;
  double overtravel_m = 0.0;
  // With a blade: the largest share of a gullet the bite filled over the cut, and how far
  // the blade cut with its gullets fuller than the blade's `fill`.
  double gullet_fill_peak = 0.0;
  double gullet_over_m = 0.0;
  // Each knot of the cut, judged, and the knots the blade reached taken together.
  std::vector<KnotEvent> knots;
  KnotTotals knot_totals;
};

// The oracle's feed at x: the entry speed on [0, entry_length), elsewhere the feed that
// holds the current limit on K_j(x), capped at the feed limit [m/s]; with a blade, never
// faster than its gullets carry in the cut's height at x.
double oracle_speed_m_s(const plant_sim::LogProfile& log, const RunLimits& limits, double x_m);

// The physical limit for the entry rule and the feed limit: the integral over x of
// dx / v(x), v = entry speed on [0, entry_length), elsewhere
// min(max feed, K1 * current_limit / K_j(x)).
double oracle_cut_time_s(const plant_sim::LogProfile& log, const RunLimits& limits);

Metrics compute_metrics(const std::vector<Sample>& trace, const plant_sim::LogProfile& log,
                        const RunLimits& limits);

}  // namespace bench

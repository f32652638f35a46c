// A whole log's breakdown, pass after pass (run_passes): the whole log's figures from its
// passes', and what `saw-bench --passes all` leaves in its output directory (docs/bench.md).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/run.hpp"
#include "plant_sim/scenario.hpp"

namespace bench {

// The passes taken together: times and overcurrents add up, peaks are the highest; the
// throughput is the sum of the passes' oracle times over the sum of their cut times.
struct Breakdown {
  std::size_t passes_planned = 0;
  std::size_t passes_cut = 0;
  bool completed = false;  // every planned pass cut and returned, no stopping fault
  double cut_time_s = 0.0;
  double oracle_cut_time_s = 0.0;
  double throughput_ratio = 0.0;
  double overcurrent_a_s = 0.0;
  double current_peak_a = 0.0;
  double gullet_fill_peak = 0.0;  // with a blade: the fullest gullet, over every pass
  double gullet_over_m = 0.0;     // and the distance cut over its limit, summed
  double floor_cut_time_s = 0.0;
  double floor_throughput_ratio = 0.0;
  double floor_overcurrent_a_s = 0.0;
  double floor_peak_a = 0.0;
  std::vector<std::string> faults;  // each once, in the order they first latched
};

Breakdown breakdown(const std::vector<RunResult>& passes, const plant_sim::Scenario& s);

// The whole breakdown as one run, for a population: sums of times, overcurrents and knots,
// the highest peak and overtravel, the RMS errors and the mean feed weighted by each
// pass's cut time, every fault; complete and returned only when every planned pass was.
// The identified values are the first pass's.
RunResult merged_run(const std::vector<RunResult>& passes, const plant_sim::Scenario& s);

// Why the breakdown failed, or empty: the first pass whose verdict failed, or a pass that
// was never cut.
std::string breakdown_verdict(const std::vector<RunResult>& passes, const plant_sim::Scenario& s);

// The whole log's keys of a scenario's log (tools/scenarios/README.md), for
// scenario_json: none for a single-pass log.
void add_whole_log_keys(const plant_sim::LogSpec& log, nlohmann::json& log_json);

// summary.json: each pass's summary under `passes` and the whole log's under `log`.
nlohmann::json breakdown_json(const std::vector<RunResult>& passes, const plant_sim::Scenario& s,
                              Controller c, const std::string& target);

// summary.json and link.log (the whole session's) in dir, and each pass's own outputs in
// dir/pass-N (N from 1), its plot among them. Returns what could not be written, or empty.
std::string write_breakdown_outputs(const std::vector<RunResult>& passes,
                                    const plant_sim::Scenario& s, Controller c,
                                    const std::string& target, const std::string& dir, bool plot);

}  // namespace bench

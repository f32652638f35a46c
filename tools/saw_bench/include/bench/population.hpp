// Population runs: N random logs through each controller, and the distribution of every
// metric. The logs are a pure function of (seed, index), so a population is the same
// whatever the thread count or order.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/log_features.hpp"
#include "bench/machine_spread.hpp"
#include "bench/run.hpp"
#include "bench/whole_log_draw.hpp"
#include "plant_sim/scenario.hpp"

namespace bench {

// The ranges of the random logs (issue 5); the saw is the paper's.
struct PopulationRanges {
  double diameter_cm[2] = {15.0, 60.0};  // the small end
  double taper_cm_per_4m[2] = {0.0, 15.0};
  double length_m[2] = {2.0, 6.0};
  double hardness[2] = {0.6, 1.8};
  int knots_max = 4;
  double knot_factor[2] = {1.3, 2.2};
  double knot_length_m[2] = {0.03, 0.15};
  double noise_a[2] = {0.1, 0.5};
  // Hardness profiles and whorls (issue 16), from a stream of each log's own: without
  // them a log is the same as with them in all else.
  bool features = true;
  LogFeatureRanges feature_ranges;
  // Whole logs cut in passes (--passes all), from a stream of their own: the stem,
  // radial hardness, whorls and setworks replace the scattered knots.
  bool whole_logs = false;
  WholeLogRanges whole_log_ranges;
};

// Whether each run draws its own machine too, and the nominal cutting power per ampere.
struct MachineDraw {
  Spread spread = Spread::none;
  double nominal_cutting_w_per_a = 0.0;
};

// Log `index` of the population drawn from `seed`, on the saw of `saw_from` (or, with
// the mill spread, on a machine drawn around it).
plant_sim::Scenario random_log(std::uint64_t seed, int index, const plant_sim::Scenario& saw_from,
                               const PopulationRanges& ranges = {},
                               const MachineDraw& machine = {});

struct Distribution {
  double mean = 0.0;
  double p5 = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double worst = 0.0;
};

// Percentiles interpolate between order statistics. worst is the minimum when higher
// is better, else the maximum.
Distribution distribution(std::vector<double> values, bool higher_is_better);

struct PopulationRun {
  int log_index = 0;
  Controller controller = Controller::self_tuning;
  RunResult result;     // without its trace
  std::string failure;  // verdict(); empty when the run passed
};

struct PopulationResult {
  std::vector<plant_sim::Scenario> logs;
  std::vector<PopulationRun> runs;  // log-major: runs[i * controllers + c]
  std::vector<Controller> controllers;
  double wall_time_s = 0.0;
  double sim_time_s = 0.0;
  int threads = 1;
  Spread spread = Spread::none;
  bool log_features = true;  // PopulationRanges::features
  bool whole_logs = false;   // PopulationRanges::whole_logs: each run the whole breakdown
  int failed_runs() const;
};

// settings: extra operator-link lines for every run.
PopulationResult run_population(int logs, std::uint64_t seed,
                                const std::vector<Controller>& controllers, int threads,
                                const plant_sim::Scenario& saw_from,
                                const std::vector<std::string>& settings = {},
                                Spread spread = Spread::none, const PopulationRanges& ranges = {});

// population.json: the distribution of each metric per controller, the failures, the speed.
nlohmann::json population_json(const PopulationResult& p, std::uint64_t seed);

// One row per run: the log's parameters and the run's metrics.
void write_population_csv(const PopulationResult& p, std::ostream& out);

}  // namespace bench

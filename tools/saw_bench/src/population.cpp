#include "bench/population.hpp"

#include "bench/passes.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <ostream>
#include <thread>

#include "bench/outputs.hpp"
#include "bench/random.hpp"
#include "plant_sim/saw_load.hpp"

namespace bench {
namespace {

struct MetricField {
  const char* name;
  double Metrics::*field;
  bool higher_is_better;
};

constexpr MetricField kMetricFields[] = {
    {"throughput_ratio", &Metrics::throughput_ratio, true},
    {"cut_time_s", &Metrics::cut_time_s, false},
    {"current_rms_error_a", &Metrics::current_rms_error_a, false},
    {"current_peak_a", &Metrics::current_peak_a, false},
    {"overcurrent_a_s", &Metrics::overcurrent_a_s, false},
    {"kj_rms_rel_error", &Metrics::kj_rms_rel_error, false},
    {"mean_feed_m_min", &Metrics::mean_feed_m_min, true},
    {"overtravel_m", &Metrics::overtravel_m, false},
};

// The causal floor's figures (RunResult::floor), beside the run's own.
constexpr MetricField kFloorFields[] = {
    {"floor_throughput_ratio", &Metrics::throughput_ratio, true},
    {"floor_peak_a", &Metrics::current_peak_a, false},
    {"floor_overcurrent_a_s", &Metrics::overcurrent_a_s, false},
    {"floor_rms_error_a", &Metrics::current_rms_error_a, false},
};

double percentile(const std::vector<double>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double f = at - static_cast<double>(below);
  return sorted[below] + f * (sorted[above] - sorted[below]);
}

nlohmann::json stats_json(const Distribution& d) {
  return {{"mean", d.mean}, {"p5", d.p5}, {"p50", d.p50}, {"p95", d.p95}, {"worst", d.worst}};
}

// The constant feeds the search found for controller column c, and what they cost.
nlohmann::json constant_feed_json(const PopulationResult& p, std::size_t c) {
  std::vector<double> feeds;
  std::vector<double> trials;
  int not_found = 0;
  for (std::size_t i = c; i < p.runs.size(); i += p.controllers.size()) {
    const RunResult& r = p.runs[i].result;
    feeds.push_back(r.constant_feed_m_min);
    trials.push_back(r.search.trials);
    not_found += r.search.found ? 0 : 1;
  }
  return {{"feed_m_min", stats_json(distribution(feeds, true))},
          {"trials", stats_json(distribution(trials, false))},
          {"no_feed_passed", not_found}};
}

}  // namespace

plant_sim::Scenario random_log(std::uint64_t seed, int index, const plant_sim::Scenario& saw_from,
                               const PopulationRanges& ranges, const MachineDraw& machine) {
  // Each log has a stream of its own, so log i is the same in any population size.
  Random base(seed);
  for (int i = 0; i < index; ++i) {
    base.next();
  }
  const std::uint64_t log_seed = base.next();
  Random rng(log_seed);
  plant_sim::Scenario s;
  s.name = "population-" + std::to_string(seed) + "-" + std::to_string(index);
  s.saw = saw_from.saw;
  plant_sim::LogSpec& log = s.log;
  log.length_m = rng.uniform(ranges.length_m);
  const double small_cm = rng.uniform(ranges.diameter_cm);
  const double large_cm = small_cm + rng.uniform(ranges.taper_cm_per_4m) * log.length_m / 4.0;
  const bool small_end_first = rng.below(2) == 0;
  log.entry_diameter_cm = small_end_first ? small_cm : large_cm;
  log.exit_diameter_cm = small_end_first ? large_cm : small_cm;
  log.hardness = rng.uniform(ranges.hardness);
  // Knots do not overlap: where they would, their factors would multiply beyond the
  // range a knot has. A draw that overlaps is drawn again (a bounded number of times).
  const int knots = rng.below(ranges.knots_max + 1);
  for (int k = 0, tries = 0; k < knots && tries < 100; ++tries) {
    plant_sim::Knot knot{};
    knot.length_m = rng.uniform(ranges.knot_length_m);
    const double span[2] = {0.0, log.length_m - knot.length_m};
    knot.at_m = rng.uniform(span);
    knot.hardness = rng.uniform(ranges.knot_factor);
    const bool overlaps = std::any_of(log.knots.begin(), log.knots.end(), [&](const auto& o) {
      return knot.at_m < o.at_m + o.length_m && o.at_m < knot.at_m + knot.length_m;
    });
    if (!overlaps) {
      log.knots.push_back(knot);
      ++k;
    }
  }
  std::sort(log.knots.begin(), log.knots.end(),
            [](const plant_sim::Knot& a, const plant_sim::Knot& b) { return a.at_m < b.at_m; });
  if (ranges.features) {
    constexpr std::uint64_t kFeatureStream = 0x6C6F672D66656174ULL;  // "log-feat"
    draw_log_features(Random(log_seed ^ kFeatureStream).next(), !small_end_first,
                      ranges.feature_ranges, log);
  }
  if (ranges.whole_logs) {
    constexpr std::uint64_t kWholeLogStream = 0x77686F6C652D6C67ULL;  // "whole-lg"
    draw_whole_log(Random(log_seed ^ kWholeLogStream).next(), !small_end_first,
                   ranges.whole_log_ranges, log);
  }
  s.sensors.current_noise_a = rng.uniform(ranges.noise_a);
  s.sensors.seed = rng.next() >> 1U;
  if (ranges.whole_logs) {
    s.sensors.scan_accuracy_cm = ranges.whole_log_ranges.scan_accuracy_cm;
  }
  s.description = std::string(small_end_first ? "small" : "large") + " end first";
  // Last, from a stream of its own: the log is the same with and without the spread.
  if (machine.spread == Spread::mill) {
    draw_machine(rng.next(), machine.nominal_cutting_w_per_a, s);
  }
  return s;
}

Distribution distribution(std::vector<double> values, bool higher_is_better) {
  Distribution d;
  if (values.empty()) {
    return d;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) {
    sum += v;
  }
  d.mean = sum / static_cast<double>(values.size());
  d.p5 = percentile(values, 0.05);
  d.p50 = percentile(values, 0.50);
  d.p95 = percentile(values, 0.95);
  d.worst = higher_is_better ? values.front() : values.back();
  return d;
}

int PopulationResult::failed_runs() const {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(),
                                        [](const PopulationRun& r) { return !r.failure.empty(); }));
}

PopulationResult run_population(int logs, std::uint64_t seed,
                                const std::vector<Controller>& controllers, int threads,
                                const plant_sim::Scenario& saw_from,
                                const std::vector<std::string>& settings, Spread spread,
                                const PopulationRanges& ranges) {
  const auto start = std::chrono::steady_clock::now();
  PopulationResult p;
  p.controllers = controllers;
  p.threads = threads;
  p.spread = spread;
  p.log_features = ranges.features;
  p.whole_logs = ranges.whole_logs;
  const MachineDraw machine{spread, plant_sim::SawLoad(saw_from.saw).cutting_w_per_a()};
  for (int i = 0; i < logs; ++i) {
    p.logs.push_back(random_log(seed, i, saw_from, ranges, machine));
  }
  const std::size_t per_log = controllers.size();
  p.runs.resize(static_cast<std::size_t>(logs) * per_log);
  std::atomic<std::size_t> next{0};
  // Each worker takes the next run; each run writes only its own slot.
  const auto work = [&] {
    for (std::size_t job = next++; job < p.runs.size(); job = next++) {
      PopulationRun& run = p.runs[job];
      run.log_index = static_cast<int>(job / per_log);
      run.controller = controllers[job % per_log];
      const plant_sim::Scenario& log = p.logs[static_cast<std::size_t>(run.log_index)];
      // A plant that cannot be built (a nameplate no circuit meets) is the bench's own
      // error for that run, not the end of the population.
      try {
        run.result = ranges.whole_logs
                         ? merged_run(run_passes(log, run.controller, false, settings), log)
                         : run_scenario(log, run.controller, false, settings);
      } catch (const std::exception& e) {
        run.result.error = e.what();
      }
      run.failure = verdict(run.result, log);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(work);
  }
  work();
  for (auto& t : pool) {
    t.join();
  }
  for (const auto& r : p.runs) {
    // The constant feed's trial runs are simulation work like any other run.
    const RunResult& res = r.result;
    p.sim_time_s += res.search.trials > 0 ? res.search.sim_time_s : res.sim_time_s;
  }
  p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p;
}

namespace {

// What the firmware identified against the truth, as relative errors over the runs of
// controller c that identified anything.
nlohmann::json identified_errors(const PopulationResult& p, std::size_t c, std::size_t per_log) {
  struct Quantity {
    const char* name;
    double RunResult::*identified;
    double RunResult::*truth;
  };
  constexpr Quantity kQuantities[] = {
      {"no_load_current_rel_error", &RunResult::identified_no_load_current_a,
       &RunResult::true_no_load_current_a},
      {"load_lag_rel_error", &RunResult::identified_load_lag_s, &RunResult::true_load_lag_s},
      {"load_lag_rel_error_at_entry", &RunResult::identified_load_lag_s,
       &RunResult::true_entry_lag_s},
      {"speed_lag_rel_error", &RunResult::identified_speed_lag_s, &RunResult::true_speed_lag_s}};
  nlohmann::json j;
  for (const Quantity& q : kQuantities) {
    std::vector<double> errors;
    for (std::size_t i = c; i < p.runs.size(); i += per_log) {
      const RunResult& r = p.runs[i].result;
      if (r.*q.identified > 0.0 && r.*q.truth > 0.0) {
        errors.push_back(r.*q.identified / r.*q.truth - 1.0);
      }
    }
    const Distribution d = distribution(errors, false);
    j[q.name] = {
        {"mean", d.mean}, {"p5", d.p5}, {"p50", d.p50}, {"p95", d.p95}, {"runs", errors.size()}};
  }
  return j;
}

// The distribution of each field over controller c's runs, of the Metrics that `of`
// picks from each run (none: the run is left out).
template <std::size_t N, typename Of>
nlohmann::json distributions(const PopulationResult& p, std::size_t c,
                             const MetricField (&fields)[N], const Of& of) {
  const std::size_t per_log = p.controllers.size();
  nlohmann::json j = nlohmann::json::object();
  for (const MetricField& f : fields) {
    std::vector<double> values;
    for (std::size_t i = c; i < p.runs.size(); i += per_log) {
      if (const Metrics* m = of(p.runs[i].result)) {
        values.push_back(m->*f.field);
      }
    }
    j[f.name] = stats_json(distribution(values, f.higher_is_better));
  }
  return j;
}

}  // namespace

nlohmann::json population_json(const PopulationResult& p, std::uint64_t seed) {
  nlohmann::json j;
  j["spread"] = p.spread == Spread::mill ? "mill" : "none";
  j["logs"] = p.logs.size();
  j["log_kinds"] = p.log_features ? "mill" : "knots";
  // Each run's metrics are then its whole breakdown's (merged_run).
  j["whole_logs"] = p.whole_logs;
  j["seed"] = seed;
  j["threads"] = p.threads;
  j["sim_time_s"] = p.sim_time_s;
  j["wall_time_s"] = p.wall_time_s;
  j["speed_x"] = p.wall_time_s > 0.0 ? p.sim_time_s / p.wall_time_s : 0.0;
  j["failed_runs"] = p.failed_runs();
  const std::size_t per_log = p.controllers.size();
  for (std::size_t c = 0; c < per_log; ++c) {
    nlohmann::json& cj = j["controllers"][name(p.controllers[c])];
    cj["metrics"] =
        distributions(p, c, kMetricFields, [](const RunResult& r) { return &r.metrics; });
    cj["floor"] = distributions(p, c, kFloorFields, [](const RunResult& r) {
      return r.floor_computed ? &r.floor : nullptr;
    });
    nlohmann::json failures = nlohmann::json::array();
    int faulted = 0;
    for (std::size_t i = c; i < p.runs.size(); i += per_log) {
      const PopulationRun& r = p.runs[i];
      faulted += r.result.faults.empty() ? 0 : 1;
      if (!r.failure.empty()) {
        failures.push_back({{"log", r.log_index}, {"failure", r.failure}});
      }
    }
    cj["identified"] = identified_errors(p, c, per_log);
    cj["runs"] = p.logs.size();
    cj["completed_runs"] = p.logs.size() - failures.size();
    cj["runs_with_faults"] = faulted;
    cj["failures"] = failures;
    if (p.controllers[c] == Controller::constant_feed) {
      cj["constant_feed"] = constant_feed_json(p, c);
    }
  }
  return j;
}

void write_population_csv(const PopulationResult& p, std::ostream& out) {
  out << "log,controller,length_m,entry_diameter_cm,exit_diameter_cm,hardness,knots,"
         "profile_points,noise_a";
  for (const MetricField& f : kMetricFields) {
    out << ',' << f.name;
  }
  for (const MetricField& f : kFloorFields) {
    out << ',' << f.name;
  }
  out << ",constant_feed_m_min,constant_feed_trials,faults,failure\n";
  for (const PopulationRun& r : p.runs) {
    const plant_sim::LogSpec& log = p.logs[static_cast<std::size_t>(r.log_index)].log;
    out << r.log_index << ',' << name(r.controller) << ',' << log.length_m << ','
        << log.entry_diameter_cm << ',' << log.exit_diameter_cm << ',' << log.hardness << ','
        << log.knots.size() << ',' << log.hardness_profile.size() << ','
        << p.logs[static_cast<std::size_t>(r.log_index)].sensors.current_noise_a;
    for (const MetricField& f : kMetricFields) {
      out << ',' << r.result.metrics.*f.field;
    }
    for (const MetricField& f : kFloorFields) {
      out << ',';
      if (r.result.floor_computed) {
        out << r.result.floor.*f.field;
      }
    }
    out << ',';
    if (r.controller == Controller::constant_feed) {
      out << r.result.constant_feed_m_min << ',' << r.result.search.trials;
    } else {
      out << ',';
    }
    std::string faults;
    for (const auto& f : r.result.faults) {
      faults += (faults.empty() ? "" : " ") + f;
    }
    out << ',' << faults << ",\"" << r.failure << "\"\n";
  }
}

}  // namespace bench

// saw-bench: the firmware on the simulated board in front of the virtual sawmill, one
// scenario or a random population at a time (docs/bench.md).
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "bench/cli.hpp"
#include "bench/outputs.hpp"
#include "bench/passes.hpp"
#include "bench/population.hpp"

namespace {

using bench::kExitOk;
using bench::kExitRunFailed;
using bench::kExitUsage;

// The population's saw: the paper's, from the project's copy of its scenario.
constexpr const char* kPaperScenario = SAW_SOURCE_DIR "/tools/scenarios/paper-fig6.json";

// The run's figures on one line (and the loops' costs on the qemu target).
void print_run(const plant_sim::Scenario& s, bench::Controller c, const bench::RunResult& r) {
  const bench::Metrics& m = r.metrics;
  std::cout << std::fixed << s.name << ' ' << bench::name(c) << ": throughput "
            << std::setprecision(3) << m.throughput_ratio << " (cut " << std::setprecision(2)
            << m.cut_time_s << " s, limit " << m.oracle_cut_time_s << " s), rms error "
            << std::setprecision(3) << m.current_rms_error_a << " A, peak " << std::setprecision(2)
            << m.current_peak_a << " A, overcurrent " << std::setprecision(3) << m.overcurrent_a_s
            << " A s, K_j error " << m.kj_rms_rel_error << ", faults " << r.faults.size() << ", "
            << std::setprecision(0) << (r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0)
            << "x real time\n";
  if (c == bench::Controller::constant_feed) {
    std::cout << std::setprecision(2) << "constant feed " << r.constant_feed_m_min << " m/min";
    if (r.search.trials > 0) {
      std::cout << " (" << r.search.trials << " trial runs from " << r.search.guess_m_min
                << (r.search.found ? "" : "; no feed passed") << ")";
    }
    std::cout << '\n';
  }
  if (r.costs.measured) {
    const bench::LoopCosts& k = r.costs;
    std::cout << std::setprecision(0) << "instructions (qemu -icount shift=" << k.icount_shift
              << "): 5 ms tick mean " << k.speed_mean << ", worst " << k.speed_worst << " over "
              << k.speed_ticks << " ticks; 40 ms tick mean " << k.load_mean << ", worst "
              << k.load_worst << " over " << k.load_ticks << " ticks\n";
  }
}

// Every pass of the log: each pass's line, then the whole log's.
int run_breakdown(const bench::Options& o, const plant_sim::Scenario& s, bench::Controller c,
                  const bench::Target& target) {
  const std::vector<bench::RunResult> passes = bench::run_passes(s, c, true, o.settings, target);
  if (!passes.front().error.empty()) {
    std::cerr << "saw-bench: run failed: " << passes.front().error << '\n';
  }
  const std::string written =
      bench::write_breakdown_outputs(passes, s, c, o.target, o.out_dir, o.plot);
  for (std::size_t k = 0; k < passes.size(); ++k) {
    if (!passes[k].trace.empty()) {
      std::cout << "pass " << k + 1 << ": ";
      print_run(s, c, passes[k]);
    }
  }
  const bench::Breakdown b = bench::breakdown(passes, s);
  std::cout << std::fixed << std::setprecision(3) << s.name << " whole log: " << b.passes_cut
            << " of " << b.passes_planned << " passes, throughput " << b.throughput_ratio
            << " (floor " << b.floor_throughput_ratio << "), peak " << std::setprecision(2)
            << b.current_peak_a << " A (floor " << b.floor_peak_a << "), overcurrent "
            << std::setprecision(3) << b.overcurrent_a_s << " A s (floor "
            << b.floor_overcurrent_a_s << "), faults " << b.faults.size() << '\n';
  if (!written.empty()) {
    std::cerr << "saw-bench: " << written << '\n';
    return kExitRunFailed;
  }
  if (const std::string why = bench::breakdown_verdict(passes, s); !why.empty()) {
    std::cerr << "saw-bench: run failed: " << why << '\n';
    return kExitRunFailed;
  }
  return kExitOk;
}

int run_single(const bench::Options& o) {
  const auto load = plant_sim::load_scenario_file(o.scenario_path);
  if (!load.scenario) {
    std::cerr << "saw-bench: " << load.error << '\n';
    return kExitUsage;
  }
  const plant_sim::Scenario& s = *load.scenario;
  if (const std::string unknown = bench::unknown_fault_names(s); !unknown.empty()) {
    std::cerr << "saw-bench: " << o.scenario_path
              << ": expected_faults: not a fault name: " << unknown << '\n';
    return kExitUsage;
  }
  const bench::Controller c = o.controllers.front();
  bench::Target target;
  target.qemu = o.target == "qemu";
  target.qemu_options.image = o.image.empty() ? bench::default_pil_image() : o.image;
  target.qemu_options.icount_shift = o.icount_shift;
  if (o.all_passes) {
    return run_breakdown(o, s, c, target);
  }
  const bench::RunResult r = bench::run_scenario(s, c, true, o.settings, target);
  // Why a run could not happen comes first, before anything that follows from it.
  if (!r.error.empty()) {
    std::cerr << "saw-bench: run failed: " << r.error << '\n';
  }
  const std::string written = bench::write_run_outputs(r, s, c, o.target, o.out_dir, o.plot);
  if (!r.trace.empty()) {  // a run that never started has no figures
    print_run(s, c, r);
  }
  if (!written.empty()) {
    std::cerr << "saw-bench: " << written << '\n';
    return kExitRunFailed;
  }
  if (const std::string why = bench::verdict(r, s); !why.empty()) {
    if (r.error.empty()) {
      std::cerr << "saw-bench: run failed: " << why << '\n';
    }
    return kExitRunFailed;
  }
  return kExitOk;
}

void print_population(const bench::Options& o, const bench::PopulationResult& p,
                      const nlohmann::json& j) {
  std::cout << std::fixed << std::setprecision(1) << o.population << " logs x "
            << o.controllers.size() << " controllers in " << p.wall_time_s << " s on " << o.threads
            << " threads (" << std::setprecision(0) << p.sim_time_s / p.wall_time_s / o.threads
            << "x real time per thread)\n";
  // failed: runs with a stopping fault or an incomplete cycle (failed-logs/ keeps the logs).
  std::cout << std::left << std::setw(15) << "controller" << std::right;
  for (const char* h : {"thr mean", "thr p5", "thr worst", "over p95 As", "rms mean A", "failed"}) {
    std::cout << std::setw(12) << h;
  }
  std::cout << '\n' << std::setprecision(3);
  for (const bench::Controller c : o.controllers) {
    const auto& cj = j["controllers"][bench::name(c)];
    const auto& mj = cj["metrics"];
    std::cout << std::left << std::setw(15) << bench::name(c) << std::right << std::setw(12)
              << mj["throughput_ratio"]["mean"].get<double>() << std::setw(12)
              << mj["throughput_ratio"]["p5"].get<double>() << std::setw(12)
              << mj["throughput_ratio"]["worst"].get<double>() << std::setw(12)
              << mj["overcurrent_a_s"]["p95"].get<double>() << std::setw(12)
              << mj["current_rms_error_a"]["mean"].get<double>() << std::setw(12)
              << cj["failures"].size() << '\n';
  }
  // The causal floor on the same logs, under the first controller's limits.
  const auto& fj = j["controllers"][bench::name(o.controllers.front())]["floor"];
  std::cout << std::left << std::setw(15) << "causal floor" << std::right << std::setw(12)
            << fj["floor_throughput_ratio"]["mean"].get<double>() << std::setw(12)
            << fj["floor_throughput_ratio"]["p5"].get<double>() << std::setw(12)
            << fj["floor_throughput_ratio"]["worst"].get<double>() << std::setw(12)
            << fj["floor_overcurrent_a_s"]["p95"].get<double>() << std::setw(12)
            << fj["floor_rms_error_a"]["mean"].get<double>() << std::setw(12) << "-" << '\n';
}

int run_population(const bench::Options& o) {
  const auto paper = plant_sim::load_scenario_file(kPaperScenario);
  if (!paper.scenario) {
    std::cerr << "saw-bench: " << paper.error << '\n';
    return kExitRunFailed;
  }
  bench::PopulationRanges ranges;
  ranges.features = o.log_features;
  ranges.whole_logs = o.all_passes;
  const bench::PopulationResult p =
      bench::run_population(o.population, o.seed, o.controllers, o.threads, *paper.scenario,
                            o.settings, o.spread, ranges);
  const nlohmann::json j = bench::population_json(p, o.seed);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  std::ofstream json(o.out_dir + "/population.json");
  json << j.dump(2) << '\n';
  std::ofstream csv(o.out_dir + "/population.csv");
  bench::write_population_csv(p, csv);
  // Every log with a failed run, as a scenario file to rerun with --scenario.
  bool logs_written = true;
  for (const auto& run : p.runs) {
    if (!run.failure.empty()) {
      const auto& log = p.logs[static_cast<std::size_t>(run.log_index)];
      std::filesystem::create_directories(o.out_dir + "/failed-logs", ec);
      std::ofstream out(o.out_dir + "/failed-logs/" + log.name + ".json");
      out << bench::scenario_json(log).dump(2) << '\n';
      logs_written = logs_written && static_cast<bool>(out);
    }
  }
  if (ec || !json || !csv || !logs_written) {
    std::cerr << "saw-bench: " << o.out_dir << ": cannot write the population files\n";
    return kExitRunFailed;
  }
  print_population(o, p, j);
  std::cout << "wrote " << o.out_dir << "/population.json and population.csv\n";
  // A trip on a random log is a result, counted above; a run that could not be set up
  // means the bench itself is broken.
  for (const auto& run : p.runs) {
    if (!run.result.error.empty()) {
      std::cerr << "saw-bench: log " << run.log_index << ", " << bench::name(run.controller) << ": "
                << run.result.error << '\n';
      return kExitRunFailed;
    }
  }
  return kExitOk;
}

int run(const std::vector<std::string>& args) {
  const bench::ParsedCommandLine parsed = bench::parse_command_line(args);
  if (!parsed.options) {
    std::cerr << "saw-bench: " << parsed.error << '\n' << bench::usage_text();
    return kExitUsage;
  }
  const bench::Options& o = *parsed.options;
  switch (o.mode) {
    case bench::Mode::help:
      std::cout << bench::usage_text();
      return kExitOk;
    case bench::Mode::population:
      return run_population(o);
    case bench::Mode::single:
      return run_single(o);
  }
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    // The bench's own failure (out of memory, a file system error): never a silent one.
    std::cerr << "saw-bench: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "saw-bench: unknown error\n";
  }
  return kExitRunFailed;
}

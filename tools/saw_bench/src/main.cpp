// saw-bench: the firmware on the simulated board in front of the virtual sawmill, one
// scenario or a random population at a time (docs/bench.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/cli.hpp"
#include "bench/outputs.hpp"
#include "bench/population.hpp"

namespace {

using bench::kExitOk;
using bench::kExitRunFailed;
using bench::kExitUsage;

// The population's saw: the paper's, from the project's copy of its scenario.
constexpr const char* kPaperScenario = SAW_SOURCE_DIR "/tools/scenarios/paper-fig6.json";

int run_single(const bench::Options& o) {
  const auto load = plant_sim::load_scenario_file(o.scenario_path);
  if (!load.scenario) {
    std::fprintf(stderr, "saw-bench: %s\n", load.error.c_str());
    return kExitUsage;
  }
  const plant_sim::Scenario& s = *load.scenario;
  if (const std::string unknown = bench::unknown_fault_names(s); !unknown.empty()) {
    std::fprintf(stderr, "saw-bench: %s: expected_faults: not a fault name: %s\n",
                 o.scenario_path.c_str(), unknown.c_str());
    return kExitUsage;
  }
  const bench::Controller c = o.controllers.front();
  const bench::RunResult r = bench::run_scenario(s, c, true, o.settings);
  const std::string written = bench::write_run_outputs(r, s, c, o.target, o.out_dir, o.plot);
  const bench::Metrics& m = r.metrics;
  std::printf(
      "%s %s: throughput %.3f (cut %.2f s, limit %.2f s), rms error %.3f A, peak %.2f A, "
      "overcurrent %.3f A s, K_j error %.3f, faults %zu, %.0fx real time\n",
      s.name.c_str(), bench::name(c), m.throughput_ratio, m.cut_time_s, m.oracle_cut_time_s,
      m.current_rms_error_a, m.current_peak_a, m.overcurrent_a_s, m.kj_rms_rel_error,
      r.faults.size(), r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0);
  if (!written.empty()) {
    std::fprintf(stderr, "saw-bench: %s\n", written.c_str());
    return kExitRunFailed;
  }
  if (const std::string why = bench::verdict(r, s); !why.empty()) {
    std::fprintf(stderr, "saw-bench: run failed: %s\n", why.c_str());
    return kExitRunFailed;
  }
  return kExitOk;
}

int run_population(const bench::Options& o) {
  const auto paper = plant_sim::load_scenario_file(kPaperScenario);
  if (!paper.scenario) {
    std::fprintf(stderr, "saw-bench: %s\n", paper.error.c_str());
    return kExitRunFailed;
  }
  const bench::PopulationResult p = bench::run_population(o.population, o.seed, o.controllers,
                                                          o.threads, *paper.scenario, o.settings);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  std::ofstream json(o.out_dir + "/population.json");
  json << bench::population_json(p, o.seed).dump(2) << '\n';
  std::ofstream csv(o.out_dir + "/population.csv");
  bench::write_population_csv(p, csv);
  if (ec || !json || !csv) {
    std::fprintf(stderr, "saw-bench: %s: cannot write the population files\n", o.out_dir.c_str());
    return kExitRunFailed;
  }
  // Every log with a failed run, as a scenario file to rerun with --scenario.
  for (const auto& run : p.runs) {
    if (!run.failure.empty()) {
      const auto& log = p.logs[static_cast<std::size_t>(run.log_index)];
      std::filesystem::create_directories(o.out_dir + "/failed-logs", ec);
      std::ofstream out(o.out_dir + "/failed-logs/" + log.name + ".json");
      out << bench::scenario_json(log).dump(2) << '\n';
    }
  }
  const nlohmann::json j = bench::population_json(p, o.seed);
  std::printf("%d logs x %zu controllers in %.1f s on %d threads (%.0fx real time per thread)\n",
              o.population, o.controllers.size(), p.wall_time_s, o.threads,
              p.sim_time_s / p.wall_time_s / o.threads);
  std::printf("%-14s %10s %10s %10s %12s %12s %8s\n", "controller", "thr mean", "thr p5",
              "thr worst", "over p95 As", "rms mean A", "failed");
  // failed: runs with a stopping fault or an incomplete cycle (failed-logs/ keeps the logs).
  for (const bench::Controller c : o.controllers) {
    const auto& mj = j["controllers"][bench::name(c)]["metrics"];
    std::printf("%-14s %10.3f %10.3f %10.3f %12.3f %12.3f %8zu\n", bench::name(c),
                mj["throughput_ratio"]["mean"].get<double>(),
                mj["throughput_ratio"]["p5"].get<double>(),
                mj["throughput_ratio"]["worst"].get<double>(),
                mj["overcurrent_a_s"]["p95"].get<double>(),
                mj["current_rms_error_a"]["mean"].get<double>(),
                j["controllers"][bench::name(c)]["failures"].size());
  }
  std::printf("wrote %s/population.json and population.csv\n", o.out_dir.c_str());
  // A trip on a random log is a result, counted above; a run that could not be set up
  // means the bench itself is broken.
  for (const auto& run : p.runs) {
    if (!run.result.error.empty()) {
      std::fprintf(stderr, "saw-bench: log %d, %s: %s\n", run.log_index,
                   bench::name(run.controller), run.result.error.c_str());
      return kExitRunFailed;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const bench::ParsedCommandLine parsed = bench::parse_command_line(args);
  if (!parsed.options) {
    std::fprintf(stderr, "saw-bench: %s\n%s", parsed.error.c_str(), bench::usage_text());
    return kExitUsage;
  }
  const bench::Options& o = *parsed.options;
  switch (o.mode) {
    case bench::Mode::help:
      std::fputs(bench::usage_text(), stdout);
      return kExitOk;
    case bench::Mode::population:
      return run_population(o);
    case bench::Mode::single:
      return run_single(o);
  }
  return kExitUsage;
}

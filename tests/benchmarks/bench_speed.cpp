// The bench's speed: one paper-fig6 run per iteration, the whole firmware in the loop
// (boot, both ticks, background, operator link), against the plant at 0.5 ms steps.
// The counter sim_x is simulated seconds per wall second; the target is 2000.
#include <benchmark/benchmark.h>

#include "bench/run.hpp"

namespace {

void BM_PaperFig6Run(benchmark::State& state) {
  const auto load =
      plant_sim::load_scenario_file(SAW_SOURCE_DIR "/tools/scenarios/paper-fig6.json");
  if (!load.scenario) {
    state.SkipWithError(load.error.c_str());
    return;
  }
  const auto controller = static_cast<bench::Controller>(state.range(0));
  double simulated_s = 0.0;
  for (auto _ : state) {
    const auto r = bench::run_scenario(*load.scenario, controller, false);
    if (!r.error.empty() || !r.metrics.cut_complete) {
      state.SkipWithError("the run failed");
      return;
    }
    simulated_s += r.sim_time_s;
  }
  state.counters["sim_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.SetLabel(bench::name(controller));
}
BENCHMARK(BM_PaperFig6Run)
    ->Arg(static_cast<int>(bench::Controller::self_tuning))
    ->Arg(static_cast<int>(bench::Controller::fixed_pid))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();  // the rate is per wall second, as the bench reports it

}  // namespace

// Host timings of the work each interrupt does, in float as on the target.
// The 40 ms figure is one K_j update, one tune and one PID step; the 5 ms one is one PI
// step. Inputs vary per iteration so nothing is hoisted out of the loop.
#include <benchmark/benchmark.h>

#include <cmath>

#include "control/incremental_pi.hpp"
#include "control/incremental_pid.hpp"
#include "control/self_tuner.hpp"
#include "identification/kj_estimator.hpp"

namespace {

constexpr identification::Excitation kCutting{true, false};

void BM_SpeedPiStep(benchmark::State& state) {
  control::IncrementalPi<float> pi({0.9F, 0.079F, 0.005F, {-120.0F, 120.0F}});
  pi.initialise(0.0F, 0.0F);
  float error = 1.0F;
  for (auto _ : state) {
    error = -error * 0.999F + 0.001F;
    benchmark::DoNotOptimize(pi.step(error));
  }
}
BENCHMARK(BM_SpeedPiStep);

void BM_KjEstimatorUpdate(benchmark::State& state) {
  identification::KjEstimator<float> estimator;
  float current = 10.0F;
  float speed = 500.0F;
  for (auto _ : state) {
    current = 0.766F * current + 0.0234F * 0.3F * speed;
    speed = speed > 900.0F ? 400.0F : speed + 1.0F;
    benchmark::DoNotOptimize(estimator.update({current, speed}, kCutting));
  }
}
BENCHMARK(BM_KjEstimatorUpdate);

void BM_SelfTunerTune(benchmark::State& state) {
  control::SelfTuner<float> tuner;
  if (tuner.configure({}) != control::TunerError::none) {
    state.SkipWithError("configure failed");
    return;
  }
  float kj = 0.01F;
  for (auto _ : state) {
    kj = kj > 0.18F ? 0.01F : kj * 1.01F;
    benchmark::DoNotOptimize(tuner.tune(kj));
  }
}
BENCHMARK(BM_SelfTunerTune);

void BM_SelfTunerConfigure(benchmark::State& state) {
  control::SelfTuner<float> tuner;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tuner.configure({}));
  }
}
BENCHMARK(BM_SelfTunerConfigure)->Unit(benchmark::kMillisecond);

// One whole 40 ms tick of the load-current loop.
void BM_LoadLoopTick(benchmark::State& state) {
  identification::KjEstimator<float> estimator;
  control::SelfTuner<float> tuner;
  if (tuner.configure({}) != control::TunerError::none) {
    state.SkipWithError("configure failed");
    return;
  }
  control::IncrementalPid<float> pid({50.0F, 1500.0F, 30.0F, 30.0F});
  pid.switch_in(136.0F, 0.0F);
  float current = 0.0F;
  float kj = 0.0263F;
  int k = 0;
  for (auto _ : state) {
    // A plant in the loop so the estimate and the tuning really move.
    kj = (++k % 400 < 10) ? 0.047F : 0.0263F;
    current = 0.766F * current + kj * 0.234F * pid.output();
    estimator.update({current, pid.output()}, kCutting);
    const auto tuned = tuner.tune(estimator.kj_a_per_rpm());
    benchmark::DoNotOptimize(pid.step(17.9F - current, tuned.coefficients));
  }
}
BENCHMARK(BM_LoadLoopTick);

}  // namespace

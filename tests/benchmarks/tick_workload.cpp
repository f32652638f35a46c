// A fixed workload for instruction counting under valgrind (tools/benchmark): the
// same 40 ms and 5 ms work as loop_benchmarks, a known number of times, in functions
// that callgrind can isolate with --toggle-collect. Counts, unlike times, repeat
// exactly on a shared machine.
#include <cstdio>

#include "control/incremental_pi.hpp"
#include "control/incremental_pid.hpp"
#include "control/self_tuner.hpp"
#include "identification/kj_estimator.hpp"

namespace {

constexpr int kTicks = 1000;

__attribute__((noinline)) float run_load_loop_ticks(identification::KjEstimator<float>& estimator,
                                                    control::SelfTuner<float>& tuner,
                                                    control::IncrementalPid<float>& pid) {
  float current = 0.0F;
  for (int k = 0; k < kTicks; ++k) {
    const float kj = (k % 400 < 10) ? 0.047F : 0.0263F;  // a knot now and then
    current = 0.766F * current + kj * 0.234F * pid.output();
    estimator.update({current, pid.output()}, {true, false});
    const auto tuned = tuner.tune(estimator.kj_a_per_rpm());
    pid.step(17.9F - current, tuned.coefficients);
  }
  return pid.output();
}

__attribute__((noinline)) float run_speed_loop_ticks(control::IncrementalPi<float>& pi) {
  float speed = 0.0F;
  for (int k = 0; k < kTicks; ++k) {
    speed += 0.2F * pi.step(500.0F - speed);
  }
  return speed;
}

__attribute__((noinline)) bool run_tuner_configure(control::SelfTuner<float>& tuner) {
  return tuner.configure({}) == control::TunerError::none;
}

}  // namespace

int main() {
  control::SelfTuner<float> tuner;
  if (!run_tuner_configure(tuner)) {
    std::puts("tuner configuration failed");
    return 1;
  }
  identification::KjEstimator<float> estimator;
  control::IncrementalPid<float> pid({50.0F, 1500.0F, 30.0F, 30.0F});
  pid.switch_in(136.0F, 0.0F);
  control::IncrementalPi<float> pi({0.9F, 0.079F, 0.005F, {-120.0F, 120.0F}});
  pi.initialise(0.0F, 0.0F);
  const float feed = run_load_loop_ticks(estimator, tuner, pid);
  const float speed = run_speed_loop_ticks(pi);
  std::printf("ticks %d feed %.1f rpm speed %.1f rpm\n", kTicks, static_cast<double>(feed),
              static_cast<double>(speed));
  return 0;
}

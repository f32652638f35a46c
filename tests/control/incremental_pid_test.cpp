// The incremental PID law: limits, anti-windup and bumpless switch-in, and a closed
// loop against the continuous load-current plant with the self-tuner in the loop.
#include "control/incremental_pid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/self_tuner.hpp"

namespace {

using Pid = control::IncrementalPid<float>;
using Limits = control::OutputLimits<float>;
using Coefficients = control::PidCoefficients<float>;

constexpr Coefficients kPid{2.0F, -2.5F, 0.6F};

TEST(IncrementalPid, OutputAndRateLimitsHold) {
  Pid pid(Limits{100.0F, 900.0F, 20.0F, 20.0F});
  pid.switch_in(300.0F, 0.0F);
  float previous = pid.output();
  for (int k = 0; k < 200; ++k) {
    const float error = (k < 100) ? 500.0F : -500.0F;
    const float u = pid.step(error, kPid);
    EXPECT_LE(std::abs(u - previous), 20.0F + 1e-4F);
    EXPECT_GE(u, 100.0F);
    EXPECT_LE(u, 900.0F);
    previous = u;
  }
  EXPECT_EQ(pid.output(), 100.0F);
  EXPECT_EQ(pid.status(), control::PidStepStatus::output_limited);
  EXPECT_TRUE(pid.at_limit());
}

TEST(IncrementalPid, FallsFasterThanItRises) {
  Pid pid(Limits{0.0F, 1000.0F, 5.0F, 25.0F});
  pid.switch_in(500.0F, 0.0F);
  const Coefficients strong{10.0F, -9.0F, 0.0F};
  EXPECT_FLOAT_EQ(pid.step(100.0F, strong), 505.0F);  // recovery: 5 per step at most
  EXPECT_EQ(pid.status(), control::PidStepStatus::rate_limited);
  EXPECT_FLOAT_EQ(pid.step(-100.0F, strong), 480.0F);  // back-off: 25 per step
  EXPECT_EQ(pid.status(), control::PidStepStatus::rate_limited);
}

TEST(IncrementalPid, NothingAccumulatesPastALimitAndItLeavesOnTheSignChange) {
  // PI coefficients, so the claim is the structural one of eq. 1.
  const Coefficients pi{1.2F, -1.0F, 0.0F};
  Pid pid(Limits{0.0F, 500.0F});
  pid.switch_in(450.0F, 10.0F);
  for (int k = 0; k < 10000; ++k) {
    pid.step(10.0F, pi);  // pushes against the upper limit for a long time
  }
  EXPECT_EQ(pid.output(), 500.0F);
  const float after = pid.step(-1.0F, pi);
  EXPECT_LT(after, 500.0F);  // off the limit on the first step of the other sign
  EXPECT_NEAR(after, 500.0F + 1.2F * -1.0F - 1.0F * 10.0F, 1e-4F);
}

TEST(IncrementalPid, SwitchInIsBumpless) {
  Pid pid(Limits{0.0F, 1000.0F, 50.0F, 50.0F});
  const float entry_speed_rpm = 136.0F;
  const float error_a = 4.0F;
  pid.switch_in(entry_speed_rpm, error_a);
  const float u = pid.step(error_a, kPid);
  // With the history filled by the present error only the integral part acts.
  EXPECT_NEAR(u - entry_speed_rpm, (kPid.p0 + kPid.p1 + kPid.p2) * error_a, 1e-4F);
}

TEST(IncrementalPid, AFeedForwardShiftMovesTheOutputWithinTheLimitsAndKeepsTheHistory) {
  Pid shifted(Limits{100.0F, 900.0F, 20.0F, 20.0F});
  Pid plain(Limits{100.0F, 900.0F, 20.0F, 20.0F});
  shifted.switch_in(300.0F, 5.0F);
  plain.switch_in(300.0F, 5.0F);
  shifted.shift(-150.0F);  // not rate-limited: the feed-forward is not the PID's step
  EXPECT_EQ(shifted.output(), 150.0F);
  // The next step's increment is the feedback's alone, as if nothing had moved.
  EXPECT_FLOAT_EQ(shifted.step(7.0F, kPid) - 150.0F, plain.step(7.0F, kPid) - 300.0F);
  shifted.shift(-1000.0F);
  EXPECT_EQ(shifted.output(), 100.0F);
  shifted.shift(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(shifted.output(), 100.0F);
}

TEST(IncrementalPid, NonFiniteInputHoldsTheOutput) {
  Pid pid(Limits{0.0F, 1000.0F});
  pid.switch_in(400.0F, 1.0F);
  EXPECT_EQ(pid.step(std::numeric_limits<float>::quiet_NaN(), kPid), 400.0F);
  EXPECT_EQ(pid.status(), control::PidStepStatus::held);
  EXPECT_EQ(pid.step(1.0F, Coefficients{std::numeric_limits<float>::infinity(), 0.0F, 0.0F}),
            400.0F);
  EXPECT_EQ(pid.status(), control::PidStepStatus::held);
  EXPECT_EQ(pid.step(1.0F, Coefficients{1e30F, 1e30F, 1e30F}), 400.0F);  // absurd gains
  EXPECT_EQ(pid.status(), control::PidStepStatus::held);
  EXPECT_EQ(pid.step(1e20F, kPid), 400.0F);  // absurd error
  EXPECT_EQ(pid.status(), control::PidStepStatus::held);
}

// A switch-in with an absurd error must not leave it in the history: the next step's
// products would overflow to inf - inf and make the feed NaN (a fuzzer's find).
TEST(IncrementalPid, AnAbsurdErrorAtSwitchInLeavesTheNextStepFinite) {
  Pid pid(Limits{50.0F, 1000.0F, 80.0F, 100.0F});
  pid.switch_in(400.0F, -8.5e37F);
  const float out = pid.step(17.9F, Coefficients{11.1F, -13.7F, 4.2F});
  ASSERT_TRUE(std::isfinite(out));
  EXPECT_FLOAT_EQ(out, 480.0F);  // p0 e alone (the history is 0), cut to max_rise
}

TEST(IncrementalPid, InvalidLimitsPinTheOutputAtZero) {
  Pid pid(Limits{900.0F, 100.0F});
  EXPECT_FALSE(pid.limits_valid());
  pid.switch_in(500.0F, 0.0F);
  EXPECT_EQ(pid.step(10.0F, kPid), 0.0F);
  EXPECT_TRUE(pid.set_limits(Limits{0.0F, 1000.0F}));
}

// The continuous plant K_N K_j / ((T_N s + 1)(T_j s + 1)) from speed reference [rpm] to
// load current [A], integrated at 1 ms with the reference held over each 40 ms step.
struct LoadPlant {
  double kj_a_per_rpm = 0.0;
  double speed_loop_time_constant_s = 0.05;
  double load_time_constant_s = 0.15;
  double speed_rpm = 0.0;
  double current_a = 0.0;

  void advance(double reference_rpm, double duration_s) {
    constexpr double kDt = 1e-3;
    const auto steps = std::lround(duration_s / kDt);
    for (long i = 0; i < steps; ++i) {
      speed_rpm += kDt * (reference_rpm - speed_rpm) / speed_loop_time_constant_s;
      current_a += kDt * (kj_a_per_rpm * speed_rpm - current_a) / load_time_constant_s;
    }
  }
};

struct LoopRun {
  double peak_a = 0.0;
  double final_error_a = 0.0;
  double first_step_change_rpm = 0.0;
  double max_speed_rpm = 0.0;
};

// Entry at a constant 136 rpm (8 m/min) until the current settles, then the
// self-tuned PID switched in bumplessly to regulate 17.9 A.
LoopRun run_closed_loop(double kj, double max_feed_rpm, int steps) {
  control::SelfTuner<float> tuner;
  EXPECT_EQ(tuner.configure({}), control::TunerError::none);
  Pid pid(Limits{50.0F, static_cast<float>(max_feed_rpm), 30.0F, 30.0F});
  LoadPlant plant{kj};
  constexpr double kEntryRpm = 136.0;
  constexpr double kSetpointA = 17.9;
  plant.advance(kEntryRpm, 2.0);
  const auto coefficients = tuner.tune(static_cast<float>(kj)).coefficients;
  pid.switch_in(static_cast<float>(kEntryRpm), static_cast<float>(kSetpointA - plant.current_a));
  LoopRun run;
  for (int k = 0; k < steps; ++k) {
    const float u = pid.step(static_cast<float>(kSetpointA - plant.current_a), coefficients);
    if (k == 0) {
      run.first_step_change_rpm = static_cast<double>(u) - kEntryRpm;
    }
    plant.advance(static_cast<double>(u), 0.04);
    run.peak_a = std::max(run.peak_a, plant.current_a);
    run.max_speed_rpm = std::max(run.max_speed_rpm, static_cast<double>(u));
  }
  run.final_error_a = kSetpointA - plant.current_a;
  return run;
}

TEST(IncrementalPidClosedLoop, ConvergesToTheSetpointForSmallAndLargeLogs) {
  for (double kj : {0.001196 * 22.0, 0.001196 * 35.0, 0.001196 * 35.0 * 1.8}) {
    const LoopRun run = run_closed_loop(kj, 1500.0, 150);
    EXPECT_LT(std::abs(run.final_error_a), 0.02) << kj;
    EXPECT_LT(run.peak_a, 17.9 * 1.10) << kj;  // tuned loop, no large overshoot
  }
}

TEST(IncrementalPidClosedLoop, SwitchInFromEntrySpeedHasNoBump) {
  // At switch-in on a 22 cm log the current (3.6 A at entry speed) is far below 17.9 A.
  // The first step must carry the integral action only, not the proportional and
  // derivative kick p0 e a zeroed history would give, and the current must rise to the
  // setpoint without overshoot.
  const double kj = 0.001196 * 22.0;
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto c = tuner.tune(static_cast<float>(kj)).coefficients;
  LoadPlant plant{kj};
  plant.advance(136.0, 2.0);
  const float error = static_cast<float>(17.9 - plant.current_a);
  Pid unlimited(Limits{50.0F, 1500.0F});
  unlimited.switch_in(136.0F, error);
  const float integral_only = (c.p0 + c.p1 + c.p2) * error;
  EXPECT_NEAR(unlimited.step(error, c) - 136.0F, integral_only, 1e-3F * integral_only);
  EXPECT_LT(3.0F * integral_only, c.p0 * error);  // the kick avoided is over three times larger
  const LoopRun run = run_closed_loop(kj, 1500.0, 50);
  EXPECT_LT(run.peak_a, 17.9 * 1.03);
}

TEST(IncrementalPidClosedLoop, RecoversFromSaturationWithoutWindup) {
  // Feed limit 400 rpm is below what 17.9 A needs on a 22 cm log (680 rpm): the loop
  // sits on the limit. Raising K_j (a knot) must bring it off at once.
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  Pid pid(Limits{50.0F, 400.0F, 30.0F, 30.0F});
  LoadPlant plant{0.001196 * 22.0};
  plant.advance(136.0, 2.0);
  pid.switch_in(136.0F, static_cast<float>(17.9 - plant.current_a));
  auto coefficients = tuner.tune(static_cast<float>(plant.kj_a_per_rpm)).coefficients;
  for (int k = 0; k < 500; ++k) {
    const float u = pid.step(static_cast<float>(17.9 - plant.current_a), coefficients);
    plant.advance(static_cast<double>(u), 0.04);
  }
  ASSERT_EQ(pid.output(), 400.0F);
  plant.kj_a_per_rpm *= 3.0;  // now 400 rpm gives 31.6 A: far too much
  coefficients = tuner.tune(static_cast<float>(plant.kj_a_per_rpm)).coefficients;
  int steps_to_leave = -1;
  double peak = 0.0;
  for (int k = 0; k < 100; ++k) {
    const float u = pid.step(static_cast<float>(17.9 - plant.current_a), coefficients);
    if (steps_to_leave < 0 && u < 400.0F) {
      steps_to_leave = k;
    }
    plant.advance(static_cast<double>(u), 0.04);
    peak = std::max(peak, plant.current_a);
  }
  EXPECT_GE(steps_to_leave, 0);
  EXPECT_LE(steps_to_leave, 2);  // the error turns negative within the plant's lag
  EXPECT_LT(std::abs(17.9 - plant.current_a), 0.05);
}

}  // namespace

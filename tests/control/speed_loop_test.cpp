// The 5 ms speed PI: the type-II design against the paper's printed gains, and the
// discrete incremental PI closed around a simulated current loop and motor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "control/incremental_pi.hpp"
#include "control/speed_loop_design.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCurrentLoopLagS = 2.0 * 0.00667;  // 2 T_DS, the paper's current loop
constexpr double kSpeedPeriodS = 0.005;
// T_sigma: current loop plus half a sample of the 5 ms loop.
constexpr double kSmallTimeConstantS = kCurrentLoopLagS + kSpeedPeriodS / 2.0;
// An illustrative drive: 1 unit of PI output (1 A of armature current reference)
// accelerates the carriage by 40 rpm/s. The design scales with it; the paper's
// phase-margin verdict does not depend on it at all.
constexpr double kAccelerationRpmPerSPerUnit = 40.0;

std::complex<double> open_loop(double kn, double tau, double km, double t_sigma, double w) {
  const std::complex<double> s(0.0, w);
  return kn * (1.0 + 1.0 / (tau * s)) * km / (s * (t_sigma * s + 1.0));
}

// Phase margin [deg] of kn (1 + 1/(tau s)) K_m / (s (T_sigma s + 1)).
double phase_margin_deg(double kn, double tau, double km, double t_sigma) {
  double lo = 1e-3;
  double hi = 1e5;
  for (int i = 0; i < 200; ++i) {  // |L| falls monotonically: bisect in log w
    const double mid = std::sqrt(lo * hi);
    (std::abs(open_loop(kn, tau, km, t_sigma, mid)) > 1.0 ? lo : hi) = mid;
  }
  return 180.0 + std::arg(open_loop(kn, tau, km, t_sigma, lo)) * 180.0 / kPi;
}

// Resonance peak max |L / (1 + L)| of the closed loop.
double resonance_peak(double kn, double tau, double km, double t_sigma) {
  double peak = 0.0;
  for (int i = 0; i < 40000; ++i) {  // w from 1e-2 to 5e6 rad/s
    const double w = 1e-2 * std::pow(1.0005, i);
    const auto l = open_loop(kn, tau, km, t_sigma, w);
    peak = std::max(peak, std::abs(l / (1.0 + l)));
  }
  return peak;
}

TEST(SpeedLoopDesign, MinimumResonanceDesignHasItsTextbookProperties) {
  for (double h : {3.0, 5.0, 8.0}) {
    const auto d = control::design_symmetric_optimum<double>(
        {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, h);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.integral_time_s, h * kSmallTimeConstantS, 1e-12);
    // The criterion's defining property: the smallest possible peak, (h + 1) / (h - 1).
    EXPECT_NEAR(
        resonance_peak(d.gain, d.integral_time_s, kAccelerationRpmPerSPerUnit, kSmallTimeConstantS),
        (h + 1.0) / (h - 1.0), 2e-3)
        << "h = " << h;
    // And the phase margin of the asymptotic crossover (h + 1) / (2 h T_sigma), to 1.5 deg.
    const double asymptotic =
        (std::atan((h + 1.0) / 2.0) - std::atan((h + 1.0) / (2.0 * h))) * 180.0 / kPi;
    EXPECT_NEAR(phase_margin_deg(d.gain, d.integral_time_s, kAccelerationRpmPerSPerUnit,
                                 kSmallTimeConstantS),
                asymptotic, 1.5)
        << "h = " << h;
  }
  const auto d5 = control::design_symmetric_optimum<double>(
      {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, 5.0);
  EXPECT_GT(phase_margin_deg(d5.gain, d5.integral_time_s, kAccelerationRpmPerSPerUnit,
                             kSmallTimeConstantS),
            40.0);
}

TEST(SpeedLoopDesign, PaperGainsHaveAlmostNoPhaseMarginWhateverThePlantGain) {
  // kn = 10.7, tau_n = 0.014 s against the current-loop lag alone (no sampling delay,
  // the most favourable case): the margin never exceeds 1.5 deg.
  double best = -180.0;
  for (int i = 0; i < 46; ++i) {  // K_m from 1e-3 to 1e5
    const double km = 1e-3 * std::pow(1.5, i);
    best = std::max(best, phase_margin_deg(10.7, 0.014, km, kCurrentLoopLagS));
  }
  EXPECT_LT(best, 1.5);
  EXPECT_GT(best, 0.0);
}

// Current loop 1/(2 T_DS s + 1) and an integrating carriage, at 0.05 ms.
struct SpeedPlant {
  double current_a = 0.0;
  double speed_rpm = 0.0;
  double load_a = 0.0;  // cutting force expressed as armature current

  void advance(double reference_a, double duration_s) {
    constexpr double kDt = 5e-5;
    const auto steps = std::lround(duration_s / kDt);
    for (long i = 0; i < steps; ++i) {
      current_a += kDt * (reference_a - current_a) / kCurrentLoopLagS;
      speed_rpm += kDt * kAccelerationRpmPerSPerUnit * (current_a - load_a);
    }
  }
};

struct StepRun {
  double overshoot = 0.0;  // fraction of the step
  double final_error_rpm = 0.0;
  double late_swing_rpm = 0.0;  // peak-to-peak over the last 0.5 s
};

StepRun speed_step(double kn, double tau, double step_rpm, double limit_a, double seconds) {
  control::IncrementalPi<float> pi({static_cast<float>(kn),
                                    static_cast<float>(tau),
                                    static_cast<float>(kSpeedPeriodS),
                                    {static_cast<float>(-limit_a), static_cast<float>(limit_a)}});
  EXPECT_EQ(pi.config_error(), control::PiConfigError::none);
  SpeedPlant plant;
  pi.initialise(0.0F, 0.0F);
  StepRun run;
  const int steps = static_cast<int>(seconds / kSpeedPeriodS);
  double late_min = 1e300;
  double late_max = -1e300;
  for (int k = 0; k < steps; ++k) {
    const auto u = static_cast<double>(pi.step(static_cast<float>(step_rpm - plant.speed_rpm)));
    plant.advance(u, kSpeedPeriodS);
    run.overshoot = std::max(run.overshoot, (plant.speed_rpm - step_rpm) / step_rpm);
    if (k >= steps - static_cast<int>(0.5 / kSpeedPeriodS)) {
      late_min = std::min(late_min, plant.speed_rpm);
      late_max = std::max(late_max, plant.speed_rpm);
    }
  }
  run.final_error_rpm = step_rpm - plant.speed_rpm;
  run.late_swing_rpm = late_max - late_min;
  return run;
}

TEST(SpeedPiClosedLoop, DesignedGainsSettleWithTheSymmetricOptimumOvershoot) {
  const auto d = control::design_symmetric_optimum<double>(
      {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, 5.0);
  const StepRun run = speed_step(d.gain, d.integral_time_s, 50.0, 1e6, 2.0);
  EXPECT_LT(std::abs(run.final_error_rpm), 0.05);
  EXPECT_LT(run.overshoot, 0.55);  // 43 % for the continuous loop; sampling adds some
  EXPECT_LT(run.late_swing_rpm, 0.1);
}

TEST(SpeedPiClosedLoop, PaperGainsDoNotSettle) {
  // The same plant, the paper's printed kn and tau_n: the sampled loop oscillates.
  const StepRun run = speed_step(10.7, 0.014, 50.0, 1e6, 2.0);
  EXPECT_GT(run.late_swing_rpm, 5.0);
}

TEST(SpeedPiClosedLoop, SaturatedStepRecoversWithoutWindup) {
  const auto d = control::design_symmetric_optimum<double>(
      {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, 5.0);
  // 1000 rpm with a 100 A limit saturates for about 0.25 s of the ramp.
  const StepRun saturated = speed_step(d.gain, d.integral_time_s, 1000.0, 100.0, 3.0);
  EXPECT_LT(std::abs(saturated.final_error_rpm), 0.5);
  EXPECT_LT(saturated.overshoot, 0.10);  // a wound-up integrator would overshoot far more
}

// The carriage runs at 500 rpm against a cutting load worth 20 A of armature current,
// held there by the analog backup. The computer takes over: initialised from the
// backup's output, the speed must not move; initialised from zero, it would sag.
double takeover_speed_dip_rpm(bool bumpless) {
  const auto d = control::design_symmetric_optimum<double>(
      {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, 5.0);
  control::IncrementalPi<float> pi({static_cast<float>(d.gain),
                                    static_cast<float>(d.integral_time_s),
                                    static_cast<float>(kSpeedPeriodS),
                                    {-100.0F, 100.0F}});
  SpeedPlant plant;
  plant.load_a = 20.0;
  plant.current_a = 20.0;
  plant.speed_rpm = 500.0;
  pi.initialise(bumpless ? 20.0F : 0.0F, 0.0F);
  double dip = 0.0;
  for (int k = 0; k < 200; ++k) {  // 1 s
    const auto u = static_cast<double>(pi.step(static_cast<float>(500.0 - plant.speed_rpm)));
    plant.advance(u, kSpeedPeriodS);
    dip = std::max(dip, 500.0 - plant.speed_rpm);
  }
  return dip;
}

TEST(SpeedPiClosedLoop, TakeoverFromTheBackupIsBumpless) {
  EXPECT_LT(takeover_speed_dip_rpm(true), 1e-3);
  EXPECT_GT(takeover_speed_dip_rpm(false), 1.0);  // the bump the initialisation avoids
}

TEST(SpeedPi, LeavesTheLimitOnTheFirstSignChangeAndInitialisesBumplessly) {
  const auto d = control::design_symmetric_optimum<double>(
      {kAccelerationRpmPerSPerUnit, kSmallTimeConstantS}, 5.0);
  control::IncrementalPi<float> pi(
      {static_cast<float>(d.gain), static_cast<float>(d.integral_time_s), 0.005F, {-50.0F, 50.0F}});
  pi.initialise(12.0F, 3.0F);
  const float first = pi.step(3.0F);
  // Only the integral part: kn T / tau_n e.
  EXPECT_NEAR(first - 12.0F, d.gain * 0.005 / d.integral_time_s * 3.0, 1e-4);
  for (int k = 0; k < 1000; ++k) {
    pi.step(100.0F);
  }
  EXPECT_EQ(pi.output(), 50.0F);
  EXPECT_LT(pi.step(-0.01F), 50.0F);
}

TEST(SpeedPi, InvalidConfigurationIsReportedAndInert) {
  control::IncrementalPi<float> pi({-1.0F, 0.014F, 0.005F, {-50.0F, 50.0F}});
  EXPECT_EQ(pi.config_error(), control::PiConfigError::non_positive_gain);
  EXPECT_EQ(pi.step(100.0F), 0.0F);
  control::IncrementalPi<float> no_tau({1.0F, 0.0F, 0.005F, {-50.0F, 50.0F}});
  EXPECT_EQ(no_tau.config_error(), control::PiConfigError::non_positive_integral_time);
  control::IncrementalPi<float> bad_limits({1.0F, 0.1F, 0.005F, {50.0F, -50.0F}});
  EXPECT_EQ(bad_limits.config_error(), control::PiConfigError::invalid_limits);
}

}  // namespace

namespace {

// The 63 % time of the fine-step closed loop above, with the IncrementalPi itself.
double simulated_rise_time_s(double kn, double tau) {
  control::IncrementalPi<double> pi({kn, tau, kSpeedPeriodS, {-1e6, 1e6}});
  SpeedPlant plant;
  double previous = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double u = pi.step(1.0 - plant.speed_rpm);
    for (int j = 0; j < 100; ++j) {
      plant.advance(u, kSpeedPeriodS / 100.0);
      if (plant.speed_rpm >= 0.63) {
        const double fraction = (0.63 - previous) / (plant.speed_rpm - previous);
        return (k + (j + fraction) / 100.0) * kSpeedPeriodS;
      }
      previous = plant.speed_rpm;
    }
  }
  return 0.0;
}

}  // namespace

TEST(SpeedLoopRiseTime, AgreesWithAFineStepSimulationOfTheSameLoop) {
  for (const double kn : {0.5, 1.0, 2.0}) {
    const auto rise = control::closed_loop_rise_time<double>(
        {kAccelerationRpmPerSPerUnit, kCurrentLoopLagS}, {kn, 0.084, true}, kSpeedPeriodS);
    ASSERT_TRUE(rise.valid) << kn;
    const double reference = simulated_rise_time_s(kn, 0.084);
    EXPECT_NEAR(rise.time_s, reference, 0.02 * reference) << kn;
  }
}

TEST(SpeedLoopRiseTime, AHeavierCarriageIsSlower) {
  const control::SpeedPiDesign<double> pi{1.0, 0.084, true};
  const auto light = control::closed_loop_rise_time<double>({60.0, 0.0143}, pi, kSpeedPeriodS);
  const auto heavy = control::closed_loop_rise_time<double>({30.0, 0.0143}, pi, kSpeedPeriodS);
  ASSERT_TRUE(light.valid && heavy.valid);
  EXPECT_GT(heavy.time_s, 1.3 * light.time_s);
}

TEST(SpeedLoopRiseTime, NonsenseOrALoopThatNeverGetsThereIsInvalid) {
  const control::SpeedPiDesign<double> pi{1.0, 0.084, true};
  EXPECT_FALSE(control::closed_loop_rise_time<double>({0.0, 0.0143}, pi, 0.005).valid);
  EXPECT_FALSE(control::closed_loop_rise_time<double>({47.0, -1.0}, pi, 0.005).valid);
  EXPECT_FALSE(
      control::closed_loop_rise_time<double>({47.0, 0.0143}, {0.0, 0.084, true}, 0.005).valid);
  // A thousand times too little gain: not at 63 % within a second.
  EXPECT_FALSE(control::closed_loop_rise_time<double>({0.047, 0.0143}, pi, 0.005).valid);
}

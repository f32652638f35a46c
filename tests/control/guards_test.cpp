// The guards of the control library, field by field, at run time: every configuration the
// target builds its loops from comes out of the parameter store, so every check must hold
// for values the compiler cannot see. Each value goes through at_run_time() (a volatile):
// with constant arguments GCC would fold the constexpr validators at compile time, and the
// code under test would never run. Each guard is met with NaN, an infinity, zero or a
// negative value, and a value beyond its upper bound, and must refuse it with its own
// reason; the value just inside the bound passes.
#include <gtest/gtest.h>

#include "at_run_time.hpp"
#include "fp_traps.hpp"

#include <cmath>

#include "control/gain_refinement.hpp"
#include "control/incremental_pi.hpp"
#include "control/incremental_pid.hpp"
#include "control/numeric.hpp"
#include "control/pid_coefficients.hpp"
#include "control/self_tuner.hpp"
#include "control/speed_loop_design.hpp"
#include "control/stability.hpp"
#include "control/tuning_model.hpp"

namespace {

using saw::test::at_run_time;
using saw::test::kInf;
using saw::test::kNan;

// --- numeric ------------------------------------------------------------------------------

TEST(NumericAtRunTime, LogAndExpOfTheEdgesGiveTheirLimits) {
  EXPECT_TRUE(std::isnan(control::log(at_run_time(kNan))));
  EXPECT_TRUE(std::isnan(control::log(at_run_time(-1.0F))));
  EXPECT_EQ(control::log(at_run_time(0.0F)), -kInf);
  EXPECT_EQ(control::log(at_run_time(kInf)), kInf);
  EXPECT_NEAR(control::log(at_run_time(1e-40F)), std::log(1e-40), 1e-4);  // subnormal
  EXPECT_TRUE(std::isnan(control::exp(at_run_time(kNan))));
  EXPECT_EQ(control::exp(at_run_time(kInf)), kInf);
  EXPECT_EQ(control::exp(at_run_time(-kInf)), 0.0F);
  EXPECT_EQ(control::exp(at_run_time(100.0F)), kInf);
  EXPECT_EQ(control::exp(at_run_time(-200.0F)), 0.0F);
}

TEST(NumericAtRunTime, TimesOutsideATenthOfAMillisecondToAThousandSecondsAreRefused) {
  EXPECT_TRUE(control::in_time_range(at_run_time(1e-4F)));
  EXPECT_TRUE(control::in_time_range(at_run_time(1e3F)));
  EXPECT_FALSE(control::in_time_range(at_run_time(0.9e-4F)));
  EXPECT_FALSE(control::in_time_range(at_run_time(1.1e3F)));
  EXPECT_FALSE(control::in_time_range(at_run_time(kNan)));
  EXPECT_FALSE(control::in_time_range(at_run_time(kInf)));
}

TEST(TuningModelAtRunTime, RefusesPeriodsAndTimeConstantsOutOfRange) {
  using control::ModelError;
  const auto error = [](float t, float tn, float tj) {
    return control::discretise_tuning_model(at_run_time(t), at_run_time(tn), at_run_time(tj)).error;
  };
  EXPECT_EQ(error(0.04F, 0.03F, 0.15F), ModelError::none);
  EXPECT_EQ(error(kNan, 0.03F, 0.15F), ModelError::sample_period_out_of_range);
  EXPECT_EQ(error(0.04F, 2e3F, 0.15F), ModelError::time_constant_out_of_range);
  EXPECT_EQ(error(0.04F, 0.03F, -1.0F), ModelError::time_constant_out_of_range);
}

// --- the PID law and the speed PI ---------------------------------------------------------

TEST(OutputLimitsAtRunTime, EveryBoundMustBeANumberAndTheBandNotInverted) {
  const auto valid = [](float lo, float hi, float rise, float fall) {
    return control::OutputLimits<float>{at_run_time(lo), at_run_time(hi), at_run_time(rise),
                                        at_run_time(fall)}
        .valid();
  };
  EXPECT_TRUE(valid(-1.0F, 1.0F, kInf, kInf));  // no rate limit
  EXPECT_TRUE(valid(1.0F, 1.0F, 0.5F, 0.5F));   // a band of one value
  EXPECT_FALSE(valid(kNan, 1.0F, 1.0F, 1.0F));
  EXPECT_FALSE(valid(-1.0F, kInf, 1.0F, 1.0F));
  EXPECT_FALSE(valid(1.0F, -1.0F, 1.0F, 1.0F));
  EXPECT_FALSE(valid(-1.0F, 1.0F, kNan, 1.0F));
  EXPECT_FALSE(valid(-1.0F, 1.0F, 1.0F, kNan));
  EXPECT_FALSE(valid(-1.0F, 1.0F, 0.0F, 1.0F));
  EXPECT_FALSE(valid(-1.0F, 1.0F, 1.0F, -1.0F));
}

TEST(IncrementalPidAtRunTime, InvalidLimitsPinTheOutputAtZero) {
  control::IncrementalPid<float> pid({at_run_time(5.0F), at_run_time(-5.0F)});
  EXPECT_FALSE(pid.limits_valid());
  EXPECT_EQ(pid.step(10.0F, {1.0F, 0.0F, 0.0F}), 0.0F);
  EXPECT_TRUE(pid.set_limits({at_run_time(-5.0F), at_run_time(5.0F)}));
  EXPECT_EQ(pid.step(1.0F, {1.0F, 0.0F, 0.0F}), 1.0F);
}

TEST(IncrementalPidAtRunTime, ASwitchInWithoutANumberStartsAtTheLowLimitWithNoHistory) {
  control::IncrementalPid<float> pid({at_run_time(-5.0F), at_run_time(5.0F)});
  pid.switch_in(at_run_time(kNan), at_run_time(kNan));
  EXPECT_EQ(pid.output(), -5.0F);
  // No history: the first step is p0 e alone.
  EXPECT_EQ(pid.step(at_run_time(1.0F), {2.0F, -1.0F, 0.5F}), -3.0F);
  pid.switch_in(at_run_time(3.0F), at_run_time(1.0F));
  EXPECT_EQ(pid.output(), 3.0F);
}

TEST(IncrementalPidAtRunTime, AnyCoefficientOrErrorOutsideItsDomainHoldsTheOutput) {
  control::IncrementalPid<float> pid({at_run_time(-50.0F), at_run_time(50.0F)});
  pid.switch_in(10.0F, 0.0F);
  const control::PidCoefficients<float> good{1.0F, -0.5F, 0.1F};
  const float huge = 1e16F;  // beyond the 1e15 the law can multiply without overflow
  for (const auto& c : {control::PidCoefficients<float>{at_run_time(kNan), -0.5F, 0.1F},
                        control::PidCoefficients<float>{1.0F, at_run_time(huge), 0.1F},
                        control::PidCoefficients<float>{1.0F, -0.5F, at_run_time(-kInf)}}) {
    EXPECT_EQ(pid.step(1.0F, c), 10.0F);
    EXPECT_EQ(pid.status(), control::PidStepStatus::held);
  }
  EXPECT_EQ(pid.step(at_run_time(huge), good), 10.0F);
  EXPECT_EQ(pid.status(), control::PidStepStatus::held);
  EXPECT_NE(pid.step(at_run_time(1.0F), good), 10.0F);
  EXPECT_EQ(pid.status(), control::PidStepStatus::ok);
}

TEST(PidCoefficientsAtRunTime, AreFiniteOnlyIfAllThreeAre) {
  EXPECT_TRUE((control::PidCoefficients<float>{at_run_time(1.0F), -1.0F, 0.0F}.finite()));
  EXPECT_FALSE((control::PidCoefficients<float>{at_run_time(kNan), -1.0F, 0.0F}.finite()));
  EXPECT_FALSE((control::PidCoefficients<float>{1.0F, at_run_time(kInf), 0.0F}.finite()));
  EXPECT_FALSE((control::PidCoefficients<float>{1.0F, -1.0F, at_run_time(-kInf)}.finite()));
}

TEST(SpeedPiAtRunTime, EachInvalidFieldIsReportedAndTheOutputStaysAtZero) {
  using control::PiConfigError;
  const auto error = [](float gain, float tau, float period, float lo, float hi) {
    control::IncrementalPi<float> pi({at_run_time(gain),
                                      at_run_time(tau),
                                      at_run_time(period),
                                      {at_run_time(lo), at_run_time(hi)}});
    if (pi.config_error() != PiConfigError::none) {
      EXPECT_EQ(pi.step(100.0F), 0.0F);
      EXPECT_EQ(pi.coefficients().p0, 0.0F);
    }
    return pi.config_error();
  };
  EXPECT_EQ(error(1.0F, 0.084F, 0.005F, -80.0F, 80.0F), PiConfigError::none);
  EXPECT_EQ(error(kNan, 0.084F, 0.005F, -80.0F, 80.0F), PiConfigError::non_positive_gain);
  EXPECT_EQ(error(0.0F, 0.084F, 0.005F, -80.0F, 80.0F), PiConfigError::non_positive_gain);
  EXPECT_EQ(error(1.0F, kInf, 0.005F, -80.0F, 80.0F), PiConfigError::non_positive_integral_time);
  EXPECT_EQ(error(1.0F, -0.1F, 0.005F, -80.0F, 80.0F), PiConfigError::non_positive_integral_time);
  EXPECT_EQ(error(1.0F, 0.084F, 0.0F, -80.0F, 80.0F), PiConfigError::non_positive_sample_period);
  EXPECT_EQ(error(1.0F, 0.084F, kNan, -80.0F, 80.0F), PiConfigError::non_positive_sample_period);
  EXPECT_EQ(error(1.0F, 0.084F, 0.005F, 80.0F, -80.0F), PiConfigError::invalid_limits);
}

TEST(SpeedLoopDesignAtRunTime, RefusesPlantsAndSpansWithoutADesign) {
  const auto valid = [](float km, float t_sigma, float h) {
    return control::design_symmetric_optimum(
               control::SpeedLoopPlant<float>{at_run_time(km), at_run_time(t_sigma)},
               at_run_time(h))
        .valid;
  };
  EXPECT_TRUE(valid(47.0F, 0.0168F, 5.0F));
  EXPECT_FALSE(valid(kNan, 0.0168F, 5.0F));
  EXPECT_FALSE(valid(-47.0F, 0.0168F, 5.0F));
  EXPECT_FALSE(valid(47.0F, kInf, 5.0F));
  EXPECT_FALSE(valid(47.0F, 0.0F, 5.0F));
  EXPECT_FALSE(valid(47.0F, 0.0168F, kNan));
  EXPECT_FALSE(valid(47.0F, 0.0168F, 1.0F));  // h must exceed 1
}

// --- stability and refinement ---------------------------------------------------------------

TEST(StabilityAtRunTime, NonFiniteOrDegenerateIsUnstable) {
  const saw::test::ScopedFpTrapsOff traps_off;                // 0/0 and overflow on purpose
  const float inside[3] = {at_run_time(1.0F), -0.5F, 0.06F};  // roots 0.2 and 0.3
  EXPECT_TRUE(control::roots_inside_radius(inside, at_run_time(1.0F)));
  EXPECT_TRUE(control::roots_inside_radius(inside, at_run_time(0.31F)));
  EXPECT_FALSE(control::roots_inside_radius(inside, at_run_time(0.29F)));
  EXPECT_FALSE(control::roots_inside_radius(inside, at_run_time(kNan)));
  EXPECT_FALSE(control::roots_inside_radius(inside, at_run_time(0.0F)));
  const float not_a_number[3] = {1.0F, at_run_time(kNan), 0.06F};
  EXPECT_FALSE(control::roots_inside_radius(not_a_number, 1.0F));
  const float zero_lead[3] = {at_run_time(0.0F), 1.0F, 0.1F};
  EXPECT_FALSE(control::roots_inside_radius(zero_lead, 1.0F));
  // Finite coefficients whose reflection coefficient overflows: 1e38 / 1e-38.
  const float overflowing[2] = {at_run_time(1e-38F), 1e38F};
  EXPECT_FALSE(control::roots_inside_radius(overflowing, 1.0F));
}

control::RefinementProblem<float> nominal_problem() {
  const auto model = control::discretise_tuning_model(at_run_time(0.04F), 0.03F, 0.15F);
  EXPECT_EQ(model.error, control::ModelError::none);
  return {model.model, at_run_time(0.2F), 40, 0.98F};
}

TEST(GainRefinementAtRunTime, AStartThatIsNotANumberOrNotStableComesBackUnusable) {
  const auto problem = nominal_problem();
  const control::PidCoefficients<float> not_a_number{at_run_time(kNan), 0.0F, 0.0F};
  const auto a = control::refine_gains(problem, not_a_number, 5);
  EXPECT_TRUE(std::isinf(a.cost));
  EXPECT_EQ(a.accepted_steps, 0);
  // A loop gain of 100 normalised: far outside the stable region.
  const control::PidCoefficients<float> unstable{at_run_time(100.0F), -50.0F, 0.0F};
  ASSERT_FALSE(control::closed_loop_stable(problem.model, unstable, problem.max_pole_radius));
  const auto b = control::refine_gains(problem, unstable, 5);
  EXPECT_TRUE(std::isinf(b.cost));
  EXPECT_EQ(b.normalised.p0, 100.0F);
}

TEST(GainRefinementAtRunTime, ADampedSystemThatIsNotPositiveDefiniteGivesNoStep) {
  const saw::test::ScopedFpTrapsOff traps_off;  // 0/0 and overflow on purpose
  float step[3] = {};
  const float gradient[3] = {at_run_time(1.0F), 1.0F, 1.0F};
  const float indefinite[3][3] = {
      {at_run_time(-1.0F), 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  EXPECT_FALSE(control::detail::solve_damped(indefinite, gradient, at_run_time(1e-3F), step));
  const float not_a_number[3][3] = {
      {at_run_time(kNan), 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  EXPECT_FALSE(control::detail::solve_damped(not_a_number, gradient, 1e-3F, step));
  const float infinite[3][3] = {
      {1.0F, 0.0F, 0.0F}, {0.0F, at_run_time(kInf), 0.0F}, {0.0F, 0.0F, 1.0F}};
  EXPECT_FALSE(control::detail::solve_damped(infinite, gradient, 1e-3F, step));
  const float identity[3][3] = {
      {at_run_time(1.0F), 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  const float infinite_gradient[3] = {0.0F, 0.0F, at_run_time(-kInf)};
  EXPECT_FALSE(control::detail::solve_damped(identity, infinite_gradient, 1e-3F, step));
  // Undamped (mu = 0), the identity gives the plain Newton step -g.
  EXPECT_TRUE(control::detail::solve_damped(identity, gradient, at_run_time(0.0F), step));
  EXPECT_EQ(step[0], -1.0F);
  EXPECT_EQ(step[2], -1.0F);
}

// --- the self-tuner -------------------------------------------------------------------------

control::TunerError tuner_error_with(void (*change)(control::SelfTunerConfig<float>&)) {
  control::SelfTunerConfig<float> c;
  change(c);
  control::SelfTuner<float> tuner;
  const control::TunerError e = tuner.configure(c);
  EXPECT_EQ(tuner.configured(), e == control::TunerError::none);
  return e;
}

TEST(SelfTunerAtRunTime, RefusesEachFieldOutsideItsRangeWithItsOwnReason) {
  using control::TunerError;
  using Config = control::SelfTunerConfig<float>;
  EXPECT_EQ(tuner_error_with([](Config& c) { c.speed_loop_gain = at_run_time(kNan); }),
            TunerError::invalid_speed_loop_gain);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.speed_loop_gain = at_run_time(1.1e3F); }),
            TunerError::invalid_speed_loop_gain);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.control_weight = at_run_time(kInf); }),
            TunerError::invalid_weight);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.control_weight = at_run_time(1.1e6F); }),
            TunerError::invalid_weight);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.current_base_a = at_run_time(0.9e-3F); }),
            TunerError::invalid_base);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.current_base_a = at_run_time(1.1e6F); }),
            TunerError::invalid_base);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.speed_base_rpm = at_run_time(kNan); }),
            TunerError::invalid_base);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.speed_base_rpm = at_run_time(2e6F); }),
            TunerError::invalid_base);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.horizon_samples = at_run_time(401); }),
            TunerError::invalid_horizon);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.max_pole_radius = at_run_time(kNan); }),
            TunerError::invalid_pole_radius);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.max_pole_radius = at_run_time(0.0F); }),
            TunerError::invalid_pole_radius);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.refine_iterations = at_run_time(-1); }),
            TunerError::invalid_refinement);
}

TEST(SelfTunerAtRunTime, TheBoundsThemselvesAreAccepted) {
  using control::TunerError;
  using Config = control::SelfTunerConfig<float>;
  EXPECT_EQ(tuner_error_with([](Config& c) { c.horizon_samples = at_run_time(4); }),
            TunerError::none);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.refine_iterations = at_run_time(0); }),
            TunerError::none);
  EXPECT_EQ(tuner_error_with([](Config& c) { c.control_weight = at_run_time(0.0F); }),
            TunerError::none);
}

TEST(SelfTunerAtRunTime, AnEstimateWhoseLoopGainIsBeyondTheTableIsRefused) {
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto good = tuner.tune(at_run_time(0.0359F));
  ASSERT_EQ(good.status, control::TuneStatus::ok);
  // Inside the estimator's plausible K_j, but 1e-8 A/rpm is a per-unit loop gain of 4e-7,
  // below the 1e-6 the tuner works with: refused, and the last stable set kept.
  const auto tiny = tuner.tune(at_run_time(1e-8F));
  EXPECT_EQ(tiny.status, control::TuneStatus::invalid_estimate);
  EXPECT_EQ(tiny.coefficients.p0, good.coefficients.p0);
  // Too large per unit: K_N = 1000 with bases that make 1 A/rpm worth 1e6 pu and more.
  control::SelfTunerConfig<float> c;
  c.speed_loop_gain = at_run_time(1e3F);
  c.current_base_a = 1e-3F;
  c.speed_base_rpm = 1e3F;
  control::SelfTuner<float> strong;
  ASSERT_EQ(strong.configure(c), control::TunerError::none);
  EXPECT_EQ(strong.tune(at_run_time(1.0F)).status, control::TuneStatus::invalid_estimate);
  EXPECT_EQ(strong.tune(at_run_time(kNan)).status, control::TuneStatus::invalid_estimate);
  EXPECT_EQ(strong.tune(at_run_time(2e3F)).status, control::TuneStatus::invalid_estimate);
}

}  // namespace

// The guards of the K_j estimator and its RLS, field by field and at run time (the
// configuration comes from the parameter store on the target). Each value goes through
// at_run_time(), a volatile, so that nothing is folded at compile time. Each field is met
// with NaN or an infinity, a value beyond each of its bounds, and the bound itself.
#include <gtest/gtest.h>

#include "at_run_time.hpp"
#include "fp_traps.hpp"

#include "identification/forgetting_rls.hpp"
#include "identification/kj_estimator.hpp"

namespace {

using identification::EstimatorConfigError;
using identification::EstimatorFault;
using identification::EstimatorStatus;
using identification::KjEstimator;
using Config = identification::KjEstimatorConfig<float>;

using saw::test::at_run_time;
using saw::test::kInf;
using saw::test::kNan;
constexpr identification::Excitation kCutting{true, false};

EstimatorConfigError error_with(void (*change)(Config&)) {
  Config c;
  change(c);
  return KjEstimator<float>::validate(c);
}

TEST(EstimatorGuards, TimingOutsideItsRangeIsRefused) {
  EXPECT_EQ(error_with([](Config& c) { c.sample_period_s = at_run_time(kNan); }),
            EstimatorConfigError::invalid_timing);
  EXPECT_EQ(error_with([](Config& c) { c.load_time_constant_s = at_run_time(2e3F); }),
            EstimatorConfigError::invalid_timing);
}

TEST(EstimatorGuards, TheStartNeedsOneToSixtyFourRows) {
  EXPECT_EQ(error_with([](Config& c) { c.initial_samples = at_run_time(0); }),
            EstimatorConfigError::invalid_initial_samples);
  EXPECT_EQ(error_with([](Config& c) { c.initial_samples = at_run_time(65); }),
            EstimatorConfigError::invalid_initial_samples);
  EXPECT_EQ(error_with([](Config& c) { c.initial_samples = at_run_time(1); }),
            EstimatorConfigError::none);
  EXPECT_EQ(error_with([](Config& c) { c.initial_samples = at_run_time(64); }),
            EstimatorConfigError::none);
}

TEST(EstimatorGuards, TheForgettingFactorIsATenthToOne) {
  EXPECT_EQ(error_with([](Config& c) { c.forgetting_factor = at_run_time(kNan); }),
            EstimatorConfigError::invalid_forgetting_factor);
  EXPECT_EQ(error_with([](Config& c) { c.forgetting_factor = at_run_time(0.09F); }),
            EstimatorConfigError::invalid_forgetting_factor);
  EXPECT_EQ(error_with([](Config& c) { c.forgetting_factor = at_run_time(1.01F); }),
            EstimatorConfigError::invalid_forgetting_factor);
  EXPECT_EQ(error_with([](Config& c) { c.forgetting_factor = at_run_time(1.0F); }),
            EstimatorConfigError::none);
}

TEST(EstimatorGuards, TheCovarianceBoundsArePositiveOrderedAndBelowTheRlsLimit) {
  using E = EstimatorConfigError;
  EXPECT_EQ(error_with([](Config& c) { c.covariance_min = at_run_time(kNan); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_min = at_run_time(0.0F); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_max = at_run_time(kInf); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_max = at_run_time(-1.0F); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_min = at_run_time(c.covariance_max); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_max = at_run_time(2e6F); }),
            E::invalid_covariance_bounds);
  EXPECT_EQ(error_with([](Config& c) { c.covariance_max = at_run_time(1e6F); }), E::none);
}

TEST(EstimatorGuards, TheKjRangeIsPositiveOrderedAndHoldsTheInitialValue) {
  using E = EstimatorConfigError;
  EXPECT_EQ(error_with([](Config& c) { c.kj_min_a_per_rpm = at_run_time(kNan); }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) { c.kj_min_a_per_rpm = at_run_time(0.0F); }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) { c.kj_max_a_per_rpm = at_run_time(kInf); }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) { c.kj_max_a_per_rpm = at_run_time(-0.5F); }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) {
              c.kj_min_a_per_rpm = at_run_time(0.5F);
              c.kj_initial_a_per_rpm = 0.5F;
            }),
            E::invalid_kj_range);  // min == max
  EXPECT_EQ(error_with([](Config& c) {
              c.kj_max_a_per_rpm = at_run_time(2e3F);
              c.kj_initial_a_per_rpm = 0.5F;
            }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) { c.kj_initial_a_per_rpm = at_run_time(kNan); }),
            E::invalid_kj_range);
  EXPECT_EQ(error_with([](Config& c) { c.kj_initial_a_per_rpm = at_run_time(0.001F); }),
            E::invalid_kj_range);  // below kj_min
  EXPECT_EQ(error_with([](Config& c) { c.kj_initial_a_per_rpm = at_run_time(0.6F); }),
            E::invalid_kj_range);  // above kj_max
  EXPECT_EQ(error_with([](Config& c) { c.kj_initial_a_per_rpm = at_run_time(c.kj_min_a_per_rpm); }),
            E::none);
}

TEST(EstimatorGuards, TheMeasurableRangesArePositiveOrderedAndBounded) {
  using E = EstimatorConfigError;
  EXPECT_EQ(error_with([](Config& c) { c.min_speed_rpm = at_run_time(kNan); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.max_abs_current_a = at_run_time(0.0F); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.max_abs_speed_rpm = at_run_time(kInf); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.min_speed_rpm = at_run_time(c.max_abs_speed_rpm); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.max_abs_current_a = at_run_time(2e5F); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.max_abs_speed_rpm = at_run_time(2e5F); }),
            E::invalid_thresholds);
  EXPECT_EQ(error_with([](Config& c) { c.max_abs_speed_rpm = at_run_time(1e5F); }), E::none);
}

TEST(EstimatorGuards, SamplesBeyondTheMeasurableRangeAreRejectedAndCountedInARow) {
  KjEstimator<float> estimator;
  ASSERT_EQ(estimator.config_error(), EstimatorConfigError::none);
  EXPECT_EQ(estimator.update({at_run_time(101.0F), 500.0F}, kCutting), EstimatorStatus::rejected);
  EXPECT_EQ(estimator.health().last_fault, EstimatorFault::input_out_of_range);
  EXPECT_EQ(estimator.update({at_run_time(-101.0F), 500.0F}, kCutting), EstimatorStatus::rejected);
  EXPECT_EQ(estimator.update({10.0F, at_run_time(-2001.0F)}, kCutting), EstimatorStatus::rejected);
  EXPECT_EQ(estimator.update({10.0F, at_run_time(kInf)}, kCutting), EstimatorStatus::rejected);
  EXPECT_EQ(estimator.health().last_fault, EstimatorFault::non_finite_input);
  EXPECT_EQ(estimator.health().consecutive_rejected, 4U);
  // At the edge of the range a sample is a measurement again (the first one only history).
  EXPECT_EQ(estimator.update({at_run_time(100.0F), 2000.0F}, kCutting), EstimatorStatus::frozen);
  EXPECT_EQ(estimator.health().consecutive_rejected, 4U);  // frozen: no verdict
  EXPECT_EQ(estimator.health().rejected, 4U);
  EXPECT_EQ(estimator.kj_a_per_rpm(), Config{}.kj_initial_a_per_rpm);
}

TEST(ForgettingRlsGuards, AStepThatWouldDivideByZeroIsRejected) {
  const saw::test::ScopedFpTrapsOff traps_off;  // 0/0 and overflow on purpose
  // No forgetting weight and no regressor: P / (0 + P 0) is not a number.
  identification::ForgettingRls<float> rls;
  rls.initialise(0.03F, 1e-2F);
  const identification::RlsBounds<float> bounds{1e-12F, 1e-2F};
  const auto p = rls.propose(at_run_time(0.0F), 1.0F, at_run_time(0.0F), bounds);
  EXPECT_EQ(p.result, identification::RlsStepResult::rejected);
  EXPECT_EQ(p.estimate, 0.03F);
  // A regressor whose innovation overflows: 1e9 x 1e30 is not finite in float.
  rls.initialise(at_run_time(1e30F), 1e-2F);
  const auto q = rls.propose(at_run_time(1e9F), 1.0F, 0.6F, bounds);
  EXPECT_EQ(q.result, identification::RlsStepResult::rejected);
  EXPECT_EQ(rls.estimate(), 1e30F);
}

}  // namespace

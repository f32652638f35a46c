// The self-tuner against a double-precision multi-start Nelder-Mead on the paper's
// criterion, and its guarantees: every returned P stable, bad input never tuned for.
#include "control/self_tuner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "paper_criterion.hpp"

namespace {

constexpr double kNominalKj = 0.001196 * 30.0;  // 30 cm log, hardness 1 [A/rpm]

template <typename Scalar>
control::SelfTunerConfig<Scalar> config_with_speed_loop(double tn) {
  control::SelfTunerConfig<Scalar> c;
  c.speed_loop_time_constant_s = static_cast<Scalar>(tn);
  return c;
}

saw::test::CriterionSetup setup_for(double kj, const control::SelfTunerConfig<double>& c) {
  saw::test::CriterionSetup s;
  s.kj_a_per_rpm = kj;
  s.speed_loop_gain = c.speed_loop_gain;
  s.control_weight = c.control_weight;
  s.current_base_a = c.current_base_a;
  s.speed_base_rpm = c.speed_base_rpm;
  s.horizon = c.horizon_samples;
  return s;
}

template <typename Scalar>
class SelfTunerAccuracy : public testing::Test {};
using Scalars = testing::Types<float, double>;
TYPED_TEST_SUITE(SelfTunerAccuracy, Scalars);

// K_j from 0.2x to 5x nominal, for T_N of 20, 50 and 80 ms: the tuner's J (evaluated
// independently in double) within 0.5 % of the reference optimum, every P stable.
TYPED_TEST(SelfTunerAccuracy, WithinHalfPercentOfReferenceOptimum) {
  using Scalar = TypeParam;
  for (double tn : {0.02, 0.05, 0.08}) {
    control::SelfTuner<Scalar> tuner;
    ASSERT_EQ(tuner.configure(config_with_speed_loop<Scalar>(tn)), control::TunerError::none);
    const auto config_double = config_with_speed_loop<double>(tn);
    const auto model = control::discretise_tuning_model(0.04, tn, 0.15).model;
    double worst_excess = -1.0;  // tuned J / reference J - 1, largest over the sweep
    for (double factor : {0.2, 0.3, 0.45, 0.7, 1.0, 1.4, 2.0, 3.0, 4.0, 5.0}) {
      const double kj = factor * kNominalKj;
      const auto result = tuner.tune(static_cast<Scalar>(kj));
      ASSERT_EQ(result.status, control::TuneStatus::ok) << "K_j x" << factor;
      const saw::test::Coefficients p = saw::test::as_coefficients(result.coefficients);
      const auto setup = setup_for(kj, config_double);
      const double tuned = saw::test::paper_cost(model, p, setup);
      const auto reference = saw::test::reference_optimum(model, setup);
      worst_excess = std::max(worst_excess, tuned / reference.cost - 1.0);
      EXPECT_LE(tuned, 1.005 * reference.cost) << "T_N " << tn << ", K_j x" << factor;
      EXPECT_LT(saw::test::largest_pole_modulus(model, p, setup), 0.98 + 1e-5);
      // The tuner's own J, in per-unit, is the one the reference computes.
      EXPECT_NEAR(result.cost_pu, tuned, 1e-3 * tuned);
    }
    std::ostringstream excess;
    excess << std::scientific << std::setprecision(3) << worst_excess;
    testing::Test::RecordProperty(
        "worst_excess_T_N_ms_" + std::to_string(static_cast<int>(tn * 1000)), excess.str());
  }
}

TEST(SelfTuner, EveryReturnedCoefficientSetIsStableOverADenseSweep) {
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto model = control::discretise_tuning_model(0.04, 0.05, 0.15).model;
  saw::test::CriterionSetup setup;
  for (int step = -300; step <= 300; ++step) {  // K_j from 1e-3x to 1e3x nominal
    setup.kj_a_per_rpm = kNominalKj * std::pow(10.0, step / 100.0);
    const auto result = tuner.tune(static_cast<float>(setup.kj_a_per_rpm));
    ASSERT_TRUE(result.status == control::TuneStatus::ok ||
                result.status == control::TuneStatus::extrapolated);
    const saw::test::Coefficients p = saw::test::as_coefficients(result.coefficients);
    ASSERT_LT(saw::test::largest_pole_modulus(model, p, setup), 0.98 + 1e-5)
        << "K_j = " << setup.kj_a_per_rpm;
  }
}

TEST(SelfTuner, TableEntriesAreReferenceOptimaAtTheirWeights) {
  control::SelfTuner<double> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto model = control::discretise_tuning_model(0.04, 0.05, 0.15).model;
  for (int i = 0; i < control::SelfTuner<double>::kTableSize; i += 6) {
    // Pick the K_j whose w is this entry's weight, with r = 0.5.
    const double w = tuner.table_weight(i);
    const double gain_pu = std::sqrt(0.5 / w);
    saw::test::CriterionSetup setup;
    setup.kj_a_per_rpm = gain_pu * setup.current_base_a / setup.speed_base_rpm;
    const auto g = tuner.table_entry(i).scaled(1.0 / setup.kj_a_per_rpm);
    const double cost = saw::test::paper_cost(model, {g.p0, g.p1, g.p2}, setup);
    const double best = saw::test::reference_optimum(model, setup).cost;
    EXPECT_LE(cost, best * (1.0 + 1e-6)) << "entry " << i << ", w = " << w;
  }
}

TEST(SelfTuner, ScalesInverselyWithKjAtFixedWeight) {
  // With r scaled by K_j^2, w is unchanged, so K_j P must be unchanged.
  control::SelfTuner<double> a;
  control::SelfTuner<double> b;
  control::SelfTunerConfig<double> ca;
  control::SelfTunerConfig<double> cb;
  cb.control_weight = ca.control_weight * 4.0;
  ASSERT_EQ(a.configure(ca), control::TunerError::none);
  ASSERT_EQ(b.configure(cb), control::TunerError::none);
  const auto pa = a.tune(kNominalKj).coefficients;
  const auto pb = b.tune(2.0 * kNominalKj).coefficients;
  EXPECT_NEAR(pa.p0, 2.0 * pb.p0, 1e-6 * std::abs(pa.p0));
  EXPECT_NEAR(pa.p1, 2.0 * pb.p1, 1e-6 * std::abs(pa.p1));
  EXPECT_NEAR(pa.p2, 2.0 * pb.p2, 1e-6 * std::abs(pa.p2) + 1e-9);
}

TEST(SelfTuner, BadEstimatesKeepTheLastStableCoefficients) {
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto good = tuner.tune(0.04F);
  ASSERT_EQ(good.status, control::TuneStatus::ok);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    0.0F, -0.03F, 1e-20F, 1e20F, std::numeric_limits<float>::denorm_min()}) {
    const auto result = tuner.tune(bad);
    EXPECT_EQ(result.status, control::TuneStatus::invalid_estimate) << bad;
    EXPECT_EQ(result.coefficients.p0, good.coefficients.p0);
    EXPECT_EQ(result.coefficients.p1, good.coefficients.p1);
    EXPECT_EQ(result.coefficients.p2, good.coefficients.p2);
  }
  EXPECT_EQ(tuner.fallback_count(), 7U);
}

TEST(SelfTuner, OutsideTheTableIsExtrapolatedAndStillStable) {
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  EXPECT_EQ(tuner.tune(5.0F).status, control::TuneStatus::extrapolated);   // w < 1e-4
  EXPECT_EQ(tuner.tune(1e-4F).status, control::TuneStatus::extrapolated);  // w > 1e2
  control::SelfTunerConfig<float> no_weight;
  no_weight.control_weight = 0.0F;  // r = 0: pure error, the table's low end
  ASSERT_EQ(tuner.configure(no_weight), control::TunerError::none);
  const auto result = tuner.tune(0.0359F);
  EXPECT_EQ(result.status, control::TuneStatus::extrapolated);
  EXPECT_TRUE(result.coefficients.finite());
}

TEST(SelfTuner, UnconfiguredHoldsTheFeed) {
  control::SelfTuner<float> tuner;
  const auto result = tuner.tune(0.03F);
  EXPECT_EQ(result.status, control::TuneStatus::not_configured);
  EXPECT_EQ(result.coefficients.p0, 0.0F);
  EXPECT_EQ(result.coefficients.p1, 0.0F);
  EXPECT_EQ(result.coefficients.p2, 0.0F);
}

TEST(SelfTuner, AFailedReconfigurationKeepsThePreviousOne) {
  control::SelfTuner<float> tuner;
  ASSERT_EQ(tuner.configure({}), control::TunerError::none);
  const auto before = tuner.tune(0.03F);
  control::SelfTunerConfig<float> bad;
  bad.horizon_samples = 0;
  EXPECT_EQ(tuner.configure(bad), control::TunerError::invalid_horizon);
  EXPECT_TRUE(tuner.configured());
  EXPECT_EQ(tuner.config().horizon_samples, 40);
  const auto after = tuner.tune(0.03F);
  EXPECT_EQ(after.status, control::TuneStatus::ok);
  EXPECT_EQ(after.coefficients.p0, before.coefficients.p0);
  EXPECT_EQ(after.coefficients.p2, before.coefficients.p2);
}

TEST(SelfTuner, AboveTheFloorsKjALogIsTunedAsOneAtTheFloor) {
  // min_weight 0.2 at r = 0.5: the floor is met at g_pu = sqrt(2.5), K_j = 0.0375 A/rpm.
  // Beyond it w stays at the floor, so K_j P stays what it is there; under it nothing
  // changes.
  control::SelfTunerConfig<double> c;
  control::SelfTunerConfig<double> floored = c;
  floored.min_weight = 0.2;
  control::SelfTuner<double> plain;
  control::SelfTuner<double> tuner;
  ASSERT_EQ(plain.configure(c), control::TunerError::none);
  ASSERT_EQ(tuner.configure(floored), control::TunerError::none);
  const double at_floor = std::sqrt(0.5 / 0.2) * c.current_base_a / c.speed_base_rpm;
  for (const double kj : {2.0 * at_floor, 4.0 * at_floor}) {
    const auto r = tuner.tune(kj);
    EXPECT_DOUBLE_EQ(r.weight, 0.2);
    const auto p = r.coefficients;
    const auto f = plain.tune(at_floor).coefficients;
    EXPECT_NEAR(kj * p.p0, at_floor * f.p0, 1e-6 * std::abs(at_floor * f.p0));
    EXPECT_NEAR(kj * p.p1, at_floor * f.p1, 1e-6 * std::abs(at_floor * f.p1));
    // The paper's w would be 4 and 16 times smaller: quicker gains.
    EXPECT_GT(std::abs(kj * plain.tune(kj).coefficients.p0), std::abs(kj * p.p0));
  }
  const double light = 0.5 * at_floor;
  EXPECT_EQ(tuner.tune(light).coefficients.p0, plain.tune(light).coefficients.p0);
}

TEST(SelfTuner, RejectsInvalidConfigurations) {
  using control::TunerError;
  const auto error_with = [](auto change) {
    control::SelfTunerConfig<float> c;
    change(c);
    control::SelfTuner<float> tuner;
    const TunerError e = tuner.configure(c);
    EXPECT_FALSE(tuner.configured());
    return e;
  };
  using Config = control::SelfTunerConfig<float>;
  EXPECT_EQ(error_with([](Config& c) { c.sample_period_s = 0.0F; }), TunerError::invalid_model);
  EXPECT_EQ(error_with([](Config& c) { c.load_time_constant_s = -1.0F; }),
            TunerError::invalid_model);
  EXPECT_EQ(error_with([](Config& c) { c.speed_loop_time_constant_s = 1e-9F; }),
            TunerError::invalid_model);
  EXPECT_EQ(error_with([](Config& c) { c.speed_loop_gain = 0.0F; }),
            TunerError::invalid_speed_loop_gain);
  EXPECT_EQ(error_with([](Config& c) { c.control_weight = -0.5F; }), TunerError::invalid_weight);
  EXPECT_EQ(error_with([](Config& c) { c.min_weight = std::nanf(""); }),
            TunerError::invalid_weight);
  EXPECT_EQ(error_with([](Config& c) { c.current_base_a = std::nanf(""); }),
            TunerError::invalid_base);
  EXPECT_EQ(error_with([](Config& c) { c.horizon_samples = 2; }), TunerError::invalid_horizon);
  EXPECT_EQ(error_with([](Config& c) { c.max_pole_radius = 1.5F; }),
            TunerError::invalid_pole_radius);
  // The plant's own pole exp(-0.04/2) = 0.98 cannot be pushed inside 0.97 by the start.
  EXPECT_EQ(error_with([](Config& c) {
              c.load_time_constant_s = 2.0F;
              c.max_pole_radius = 0.97F;
            }),
            TunerError::invalid_pole_radius);
  EXPECT_EQ(error_with([](Config& c) { c.refine_iterations = 1000; }),
            TunerError::invalid_refinement);
}

}  // namespace

// The normalised criterion against the paper's eq. 15-17 evaluated directly in physical
// units, and its linearisation against finite differences.
#include "control/step_cost.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "control/tuning_model.hpp"
#include "paper_criterion.hpp"

namespace {

TEST(StepCost, NormalisedCostEqualsPaperCostInPerUnit) {
  const auto m = control::discretise_tuning_model(0.04, 0.05, 0.15).model;
  for (double kj : {0.008, 0.0359, 0.15}) {
    saw::test::CriterionSetup s;
    s.kj_a_per_rpm = kj;
    const double gain = s.speed_loop_gain * kj;
    const double gain_pu = gain * s.speed_base_rpm / s.current_base_a;
    const double weight = s.control_weight / (gain_pu * gain_pu);
    for (const control::PidCoefficients<double> normalised :
         {control::PidCoefficients<double>{0.8, -0.3, -0.24},
          control::PidCoefficients<double>{2.0, -1.6, 0.0},
          control::PidCoefficients<double>{4.4, -5.2, 1.37}}) {
      const auto physical = normalised.scaled(1.0 / gain);
      const double want = saw::test::paper_cost(m, {physical.p0, physical.p1, physical.p2}, s);
      EXPECT_NEAR(control::step_cost(m, normalised, weight, s.horizon), want, 1e-10 * want);
      EXPECT_NEAR(control::step_cost_linearisation(m, normalised, weight, s.horizon).cost, want,
                  1e-10 * want);
    }
  }
}

TEST(StepCost, GradientMatchesFiniteDifferences) {
  const auto m = control::discretise_tuning_model(0.04, 0.05, 0.15).model;
  const control::PidCoefficients<double> g{1.1, -0.6, -0.1};
  const double w = 0.3;
  const auto lin = control::step_cost_linearisation(m, g, w, 40);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    auto plus = g;
    auto minus = g;
    double* pp = j == 0 ? &plus.p0 : (j == 1 ? &plus.p1 : &plus.p2);
    double* pm = j == 0 ? &minus.p0 : (j == 1 ? &minus.p1 : &minus.p2);
    *pp += h;
    *pm -= h;
    const double derivative =
        (control::step_cost(m, plus, w, 40) - control::step_cost(m, minus, w, 40)) / (2 * h);
    EXPECT_NEAR(2.0 * lin.gradient[j], derivative, 1e-6 * std::max(1.0, std::abs(derivative)));
  }
  // The Gauss-Newton matrix is symmetric positive definite here.
  Eigen::Matrix3d n;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      n(a, b) = lin.normal[a][b];
    }
  }
  EXPECT_LT((n - n.transpose()).norm(), 1e-12);
  EXPECT_GT(n.eigenvalues().real().minCoeff(), 0.0);
}

TEST(StepCost, DivergingLoopIsInfiniteWithoutOverflow) {
  const auto m = control::discretise_tuning_model(0.04F, 0.05F, 0.15F).model;
  const control::PidCoefficients<float> wild{60.0F, -20.0F, 30.0F};
  const float cost = control::step_cost(m, wild, 0.2F, 400);
  EXPECT_TRUE(std::isinf(cost));
  EXPECT_TRUE(control::step_cost_linearisation(m, wild, 0.2F, 400).diverged);
}

}  // namespace

// The tuning model's a1, a2, b0, b1 against a zero-order-hold discretisation computed
// here from the state-space model with Eigen's matrix exponential.
#include "control/tuning_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace {

constexpr double kPeriodS = 0.04;
constexpr double kLoadTimeConstantS = 0.15;

struct Reference {
  double a1, a2, b0, b1;
};

// 1/((T_N s + 1)(T_j s + 1)) as x1' = (u - x1)/T_N, x2' = (x1 - x2)/T_j, y = x2.
// exp([[A B],[0 0]] T) = [[Phi Gamma],[0 1]], then H(z) = C (zI - Phi)^-1 Gamma with
// adj(zI - Phi) = (z - tr Phi) I + Phi for a 2x2 matrix.
Reference matrix_exponential_reference(double t, double tn, double tj) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = -1.0 / tn;
  m(1, 0) = 1.0 / tj;
  m(1, 1) = -1.0 / tj;
  m(0, 2) = 1.0 / tn;
  const Eigen::Matrix3d e = (m * t).exp();
  const Eigen::Matrix2d phi = e.topLeftCorner<2, 2>();
  const Eigen::Vector2d gamma = e.topRightCorner<2, 1>();
  const Eigen::RowVector2d c(0.0, 1.0);
  const double trace = phi.trace();
  return {-trace, phi.determinant(), c * gamma,
          c * (phi - trace * Eigen::Matrix2d::Identity()) * gamma};
}

void expect_relative(double got, double want, double tolerance, const char* what, double tn) {
  EXPECT_NEAR(got, want, tolerance * std::abs(want)) << what << " at T_N = " << tn;
}

class TuningModelAgainstMatrixExponential : public testing::TestWithParam<double> {};

TEST_P(TuningModelAgainstMatrixExponential, MatchesInDouble) {
  const double tn = GetParam();
  const auto result = control::discretise_tuning_model(kPeriodS, tn, kLoadTimeConstantS);
  ASSERT_EQ(result.error, control::ModelError::none);
  const Reference want = matrix_exponential_reference(kPeriodS, tn, kLoadTimeConstantS);
  expect_relative(result.model.a1, want.a1, 1e-6, "a1", tn);
  expect_relative(result.model.a2, want.a2, 1e-6, "a2", tn);
  expect_relative(result.model.b0, want.b0, 1e-6, "b0", tn);
  expect_relative(result.model.b1, want.b1, 1e-6, "b1", tn);
}

TEST_P(TuningModelAgainstMatrixExponential, MatchesInFloat) {
  const double tn = GetParam();
  const auto result = control::discretise_tuning_model(
      static_cast<float>(kPeriodS), static_cast<float>(tn), static_cast<float>(kLoadTimeConstantS));
  ASSERT_EQ(result.error, control::ModelError::none);
  // The reference sees the same float-rounded inputs, evaluated in double.
  const auto rounded = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  const Reference want =
      matrix_exponential_reference(rounded(kPeriodS), rounded(tn), rounded(kLoadTimeConstantS));
  const auto& m = result.model;
  expect_relative(static_cast<double>(m.a1), want.a1, 2e-6, "a1", tn);
  expect_relative(static_cast<double>(m.a2), want.a2, 2e-6, "a2", tn);
  expect_relative(static_cast<double>(m.b0), want.b0, 2e-5, "b0", tn);
  expect_relative(static_cast<double>(m.b1), want.b1, 2e-5, "b1", tn);
}

// 20, 50 and 80 ms as in docs/paper.md (departure 2), a fast and a slow one, and T_N
// equal to T_j and within a part in 10^7 of it, where the paper's closed form divides 0
// by 0.
INSTANTIATE_TEST_SUITE_P(SpeedLoopTimeConstants, TuningModelAgainstMatrixExponential,
                         testing::Values(0.005, 0.02, 0.05, 0.08, 0.15, 0.15 * (1.0 + 1e-7), 0.4));

TEST(TuningModel, PaperClosedFormsForB0B1A1AreTheZeroOrderHoldOnes) {
  for (double tn : {0.02, 0.05, 0.08}) {
    const double tj = kLoadTimeConstantS;
    const double t = kPeriodS;
    const double en = std::exp(-t / tn);
    const double ej = std::exp(-t / tj);
    const double den = 1.0 / tj - 1.0 / tn;
    const double b0 = ((1.0 / tj) * (1.0 - en) - (1.0 / tn) * (1.0 - ej)) / den;
    const double b1 = ((1.0 / tn) * (1.0 - ej) * en - (1.0 / tj) * (1.0 - en) * ej) / den;
    const auto m = control::discretise_tuning_model(t, tn, tj).model;
    EXPECT_NEAR(m.b0, b0, 1e-12);
    EXPECT_NEAR(m.b1, b1, 1e-12);
    EXPECT_NEAR(m.a1, -(ej + en), 1e-15);
    // The garbled printed a2, e^-T (1/T_j + 1/T_N), is not the model's a2.
    const double printed_a2 = std::exp(-t) * (1.0 / tj + 1.0 / tn);
    EXPECT_GT(std::abs(printed_a2 - m.a2), 10.0);
  }
}

TEST(TuningModel, UnitDcGainAndRejectsNonPositiveInputs) {
  const auto m = control::discretise_tuning_model(0.04, 0.05, 0.15).model;
  EXPECT_NEAR((m.b0 + m.b1) / (1.0 + m.a1 + m.a2), 1.0, 1e-12);
  EXPECT_EQ(control::discretise_tuning_model(0.0, 0.05, 0.15).error,
            control::ModelError::sample_period_out_of_range);
  EXPECT_EQ(control::discretise_tuning_model(0.04, -0.05, 0.15).error,
            control::ModelError::time_constant_out_of_range);
  EXPECT_EQ(control::discretise_tuning_model(0.04, 0.05, std::nan("")).error,
            control::ModelError::time_constant_out_of_range);
}

}  // namespace

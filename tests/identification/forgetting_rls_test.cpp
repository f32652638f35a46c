// The forgetting-factor RLS against exponentially weighted batch least squares solved
// by Eigen on random sequences.
#include "identification/forgetting_rls.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

struct Row {
  double phi;
  double y;
};

// argmin over theta of  w0 (theta - theta0)^2 / P0 + sum_i w_i (y_i - phi_i theta)^2,
// with w_i = rho^(2 (k - i)) and w0 = rho^(2 k): the prior decays like the oldest row.
double weighted_batch(const std::vector<Row>& rows, std::size_t count, double rho, double theta0,
                      double p0) {
  Eigen::MatrixXd a(count + 1, 1);
  Eigen::VectorXd b(count + 1);
  const double prior_weight = std::pow(rho, static_cast<double>(count)) / std::sqrt(p0);
  a(0, 0) = prior_weight;
  b(0) = prior_weight * theta0;
  for (std::size_t i = 0; i < count; ++i) {
    const double w = std::pow(rho, static_cast<double>(count - 1 - i));
    a(static_cast<Eigen::Index>(i + 1), 0) = w * rows[i].phi;
    b(static_cast<Eigen::Index>(i + 1)) = w * rows[i].y;
  }
  return a.colPivHouseholderQr().solve(b)(0);
}

template <typename Scalar>
double worst_relative_error(double rho, unsigned seed, std::size_t length) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> regressor(0.2, 3.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Row> rows;
  double theta = 1.7;
  for (std::size_t i = 0; i < length; ++i) {
    if (i % 37 == 0) {
      // Positive like K_j, so a relative error is well defined all along.
      theta = 0.5 + 1.5 * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    }
    const double phi = regressor(rng);
    // Rounded to Scalar so both sides see exactly the same data.
    const auto rounded = [](double v) { return static_cast<double>(static_cast<Scalar>(v)); };
    rows.push_back({rounded(phi), rounded(theta * phi + noise(rng))});
  }
  const double theta0 = 0.3;
  const double p0 = 10.0;
  identification::ForgettingRls<Scalar> rls;
  rls.initialise(static_cast<Scalar>(theta0), static_cast<Scalar>(p0));
  const identification::RlsBounds<Scalar> unbounded{
      std::numeric_limits<Scalar>::min(), identification::ForgettingRls<Scalar>::kMaxCovariance};
  double worst = 0.0;
  for (std::size_t k = 0; k < length; ++k) {
    const auto proposal =
        rls.propose(static_cast<Scalar>(rows[k].phi), static_cast<Scalar>(rows[k].y),
                    static_cast<Scalar>(rho), unbounded);
    EXPECT_EQ(proposal.result, identification::RlsStepResult::ok);
    rls.commit(proposal);
    const double want = weighted_batch(rows, k + 1, rho, theta0, p0);
    worst = std::max(worst, std::abs(static_cast<double>(rls.estimate()) - want) / std::abs(want));
  }
  return worst;
}

TEST(ForgettingRls, EqualsWeightedBatchLeastSquaresInDouble) {
  for (double rho : {0.6, 0.9, 0.99, 1.0}) {
    for (unsigned seed : {1U, 2U, 3U}) {
      EXPECT_LT(worst_relative_error<double>(rho, seed, 300), 1e-9) << rho;
    }
  }
}

TEST(ForgettingRls, EqualsWeightedBatchLeastSquaresInFloat) {
  for (double rho : {0.6, 0.9, 0.99}) {
    for (unsigned seed : {4U, 5U, 6U}) {
      EXPECT_LT(worst_relative_error<float>(rho, seed, 300), 1e-4) << rho;
    }
  }
}

TEST(ForgettingRls, CovarianceUpdateIsThePapersEquation9) {
  identification::ForgettingRls<double> rls;
  rls.initialise(0.0, 0.02);
  const auto p = rls.propose(3.0, 1.0, 0.6, {1e-12, 1e3});
  EXPECT_DOUBLE_EQ(p.covariance, 0.02 / (0.36 + 0.02 * 9.0));
  EXPECT_DOUBLE_EQ(p.innovation, 1.0);
}

TEST(ForgettingRls, CovarianceStaysWithinItsBoundsWithoutExcitation) {
  identification::ForgettingRls<float> rls;
  rls.initialise(1.0F, 1e-3F);
  const identification::RlsBounds<float> bounds{1e-9F, 1e-2F};
  for (int k = 0; k < 100000; ++k) {
    const auto p = rls.propose(0.0F, 0.1F, 0.6F, bounds);  // phi = 0: P would grow 2.8x
    ASSERT_NE(p.result, identification::RlsStepResult::rejected);
    rls.commit(p);
    ASSERT_LE(rls.covariance(), 1e-2F);
    ASSERT_GE(rls.covariance(), 1e-9F);
  }
  EXPECT_EQ(rls.covariance(), 1e-2F);
  EXPECT_EQ(rls.estimate(), 1.0F);  // no regressor, no information, no change
}

TEST(ForgettingRls, NonFiniteOrOutOfRangeProposalIsRejected) {
  identification::ForgettingRls<float> rls;
  rls.initialise(0.5F, 1e-3F);
  const identification::RlsBounds<float> bounds{1e-9F, 1e-2F};
  EXPECT_EQ(rls.propose(std::nanf(""), 1.0F, 0.6F, bounds).result,
            identification::RlsStepResult::rejected);
  EXPECT_EQ(rls.propose(1.0F, std::numeric_limits<float>::infinity(), 0.6F, bounds).result,
            identification::RlsStepResult::rejected);
  // Beyond the safe domain P phi^2 could overflow: refused before any arithmetic.
  EXPECT_EQ(rls.propose(1e30F, 1.0F, 0.6F, bounds).result, identification::RlsStepResult::rejected);
  EXPECT_EQ(rls.propose(1.0F, -1e30F, 0.6F, bounds).result,
            identification::RlsStepResult::rejected);
  EXPECT_NE(rls.propose(1e9F, 1e9F, 0.6F, bounds).result, identification::RlsStepResult::rejected);
  EXPECT_EQ(rls.estimate(), 0.5F);
}

}  // namespace

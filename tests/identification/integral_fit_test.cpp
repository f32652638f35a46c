// The integral-form fit: a first-order step response and an accelerating carriage give
// back their parameters, with noise; a move without excitation or with a bad sample is
// not fitted.
#include "identification/integral_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using identification::FitStatus;
using identification::IntegralFit;

// T dy/dt + y = K u sampled every dt, u stepping at t = 0, with white noise on y; rows
// from t0 on as the firmware makes them.
IntegralFit<double> first_order_rows(double k, double t, double u, double noise_sd, double t0,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  constexpr double kDt = 0.005;
  IntegralFit<double> fit;
  double integral_y = 0.0;
  double integral_u = 0.0;
  const double y0 = k * u * (1.0 - std::exp(-t0 / t));
  for (int step = 1; step < 200; ++step) {
    const double time = t0 + step * kDt;
    const double y = k * u * (1.0 - std::exp(-time / t));
    integral_y += kDt * k * u * (1.0 - std::exp(-(time - kDt / 2.0) / t));
    integral_u += kDt * u;
    fit.add(integral_y, integral_u, -(y + noise(rng) - y0));
  }
  return fit;
}

TEST(IntegralFit, RecoversGainAndLagOfAStepResponse) {
  const auto r = first_order_rows(0.036, 0.15, 136.0, 0.0, 0.0, 1).solve(6U, 1e-3);
  ASSERT_EQ(r.status, FitStatus::ok);
  EXPECT_NEAR(r.theta1, 0.036, 0.036 * 1e-3);
  EXPECT_NEAR(r.theta2, 0.15, 0.15 * 1e-3);
}

TEST(IntegralFit, StartingPartWayUpTheStepChangesNothing) {
  const auto r = first_order_rows(0.036, 0.15, 136.0, 0.0, 0.08, 1).solve(6U, 1e-3);
  ASSERT_EQ(r.status, FitStatus::ok);
  EXPECT_NEAR(r.theta2, 0.15, 0.15 * 1e-3);
}

TEST(IntegralFit, NoiseOnTheOutputCostsLittle) {
  // 0.1 A of noise on a 4.9 A step.
  const auto r = first_order_rows(0.036, 0.15, 136.0, 0.1, 0.0, 7).solve(6U, 1e-3);
  ASSERT_EQ(r.status, FitStatus::ok);
  EXPECT_NEAR(r.theta1, 0.036, 0.036 * 0.02);
  EXPECT_NEAR(r.theta2, 0.15, 0.15 * 0.05);
}

TEST(IntegralFit, ConstantInputAndOutputIsNotExcitation) {
  IntegralFit<double> fit;
  for (int k = 1; k < 50; ++k) {
    fit.add(2.0 * k, 1.0 * k, -0.5 * k);  // both regressors proportional
  }
  EXPECT_EQ(fit.solve(6U, 1e-3).status, FitStatus::ill_conditioned);
}

TEST(IntegralFit, TooFewRowsAreNotAFit) {
  IntegralFit<double> fit;
  fit.add(1.0, 1.0, 0.0);
  fit.add(1.0, 0.0, 1.0);
  EXPECT_EQ(fit.solve(6U, 1e-3).status, FitStatus::too_few_rows);
  EXPECT_EQ(fit.solve(2U, 1e-3).status, FitStatus::ok);
}

TEST(IntegralFit, ANonFiniteRowPoisonsTheMoveUntilReset) {
  auto fit = first_order_rows(0.036, 0.15, 136.0, 0.0, 0.0, 1);
  fit.add(std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0);
  EXPECT_EQ(fit.solve(6U, 1e-3).status, FitStatus::non_finite);
  fit.reset();
  EXPECT_EQ(fit.rows(), 0U);
  EXPECT_EQ(fit.solve(6U, 1e-3).status, FitStatus::too_few_rows);
}

TEST(IntegralFit, RecoversAccelerationAndFriction) {
  // dn/dt = K_m i - c, with the current stepping up, holding and reversing.
  constexpr double kKm = 47.0;
  constexpr double kFriction = 30.0;
  constexpr double kDt = 0.005;
  IntegralFit<double> fit;
  double n = 0.0;
  double integral_i = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const double i = k < 100 ? 20.0 : (k < 300 ? 0.7 : -10.0);
    n += (kKm * i - kFriction) * kDt;
    integral_i += i * kDt;
    fit.add(n, integral_i, -k * kDt);
  }
  const auto r = fit.solve(40U, 1e-3);
  ASSERT_EQ(r.status, FitStatus::ok);
  EXPECT_NEAR(r.theta1, kKm, 1e-6);
  EXPECT_NEAR(r.theta2, kFriction, 1e-4);
}

}  // namespace

// The Jury step-down test against the roots Eigen finds for the same polynomial.
#include "control/stability.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace {

// Largest root modulus of c[0] z^4 + ... + c[4] from the companion matrix.
double largest_root_modulus(const double (&c)[5]) {
  Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 4; ++i) {
    companion(0, i) = -c[i + 1] / c[0];
  }
  for (int i = 1; i < 4; ++i) {
    companion(i, i - 1) = 1.0;
  }
  return companion.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Stability, JuryAgreesWithEigenRootsOnRandomPolynomials) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> root_modulus(0.0, 1.3);
  std::uniform_real_distribution<double> angle(0.0, 3.14159265358979);
  int stable = 0;
  int unstable = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Two conjugate pairs with random moduli: a real polynomial with known roots.
    const double r1 = root_modulus(rng);
    const double r2 = root_modulus(rng);
    const double w1 = angle(rng);
    const double w2 = angle(rng);
    const double p1[3] = {1.0, -2.0 * r1 * std::cos(w1), r1 * r1};
    const double p2[3] = {1.0, -2.0 * r2 * std::cos(w2), r2 * r2};
    double c[5] = {};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        c[i + j] += p1[i] * p2[j];
      }
    }
    const double modulus = largest_root_modulus(c);
    for (double radius : {1.0, 0.9}) {
      if (std::abs(modulus - radius) < 1e-6) {
        continue;  // too close to the boundary to call
      }
      const bool want = modulus < radius;
      EXPECT_EQ(control::roots_inside_radius(c, radius), want)
          << "largest root " << modulus << ", radius " << radius;
      (want ? stable : unstable) += 1;
    }
  }
  EXPECT_GT(stable, 5000);  // both answers were exercised
  EXPECT_GT(unstable, 5000);
}

TEST(Stability, ClosedLoopCharacteristicMatchesPolynomialProduct) {
  const control::TuningModel<double> m{-1.2, 0.34, 0.076, 0.053};
  const control::PidCoefficients<double> g{0.8, -0.3, -0.24};
  const auto poly = control::closed_loop_characteristic(m, g);
  // A (1 - q^-1) + q^-1 B G, multiplied out with Eigen-free plain convolution.
  const double a[3] = {1.0, m.a1, m.a2};
  const double q[2] = {1.0, -1.0};
  const double b[2] = {m.b0, m.b1};
  const double gg[3] = {g.p0, g.p1, g.p2};
  double want[5] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      want[i + j] += a[i] * q[j];
    }
  }
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) {
      want[1 + i + j] += b[i] * gg[j];
    }
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(poly.c[i], want[i], 1e-15) << i;
  }
}

TEST(Stability, NonFiniteOrDegenerateIsUnstable) {
  const double nan_poly[3] = {1.0, std::nan(""), 0.1};
  EXPECT_FALSE(control::roots_inside_radius(nan_poly, 1.0));
  const double zero_lead[3] = {0.0, 1.0, 0.1};
  EXPECT_FALSE(control::roots_inside_radius(zero_lead, 1.0));
  const double on_circle[2] = {1.0, -1.0};  // z = 1, the integrator itself
  EXPECT_FALSE(control::roots_inside_radius(on_circle, 1.0));
  const double inside[2] = {1.0, -0.5};
  EXPECT_TRUE(control::roots_inside_radius(inside, 1.0));
  EXPECT_FALSE(control::roots_inside_radius(inside, 0.4));
}

}  // namespace

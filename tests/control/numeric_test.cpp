// The freestanding math against the C library, over the ranges the loops use and the
// edges where a naive implementation overflows or loses accuracy.
#include "control/numeric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

template <typename T>
double relative_error(T got, T want) {
  return std::abs(static_cast<double>(got) - static_cast<double>(want)) /
         std::abs(static_cast<double>(want));
}

TEST(Numeric, ExpMatchesLibmInDoubleAndFloat) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> wide(-700.0, 700.0);
  std::uniform_real_distribution<double> narrow(-5.0, 5.0);
  double worst_double = 0.0;
  double worst_float = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = (i % 2 == 0) ? wide(rng) : narrow(rng);
    worst_double = std::max(worst_double, relative_error(control::exp(x), std::exp(x)));
    const auto xf = static_cast<float>(x / 8.0);  // float range is +-88
    worst_float = std::max(worst_float, relative_error(control::exp(xf), std::exp(xf)));
  }
  EXPECT_LT(worst_double, 4e-15);
  EXPECT_LT(worst_float, 4e-7);
}

TEST(Numeric, ExpEdgesDoNotOverflow) {
  const float big = 88.73F;  // just above ln(FLT_MAX) = 88.7228
  EXPECT_TRUE(std::isinf(control::exp(big)));
  EXPECT_EQ(control::exp(-200.0F), 0.0F);
  EXPECT_NEAR(control::exp(88.0F) / std::exp(88.0F), 1.0F, 1e-6F);
  EXPECT_GT(control::exp(-100.0F), 0.0F);  // subnormal result, not flushed
  EXPECT_NEAR(control::exp(-100.0F) / std::exp(-100.0F), 1.0F, 1e-3F);
  EXPECT_EQ(control::exp(0.0), 1.0);
  EXPECT_TRUE(std::isnan(control::exp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(control::exp(-std::numeric_limits<double>::infinity()), 0.0);
}

TEST(Numeric, LogMatchesLibm) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  double worst_double = 0.0;
  double worst_float = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = std::pow(10.0, exponent(rng));
    worst_double = std::max(worst_double, std::abs(control::log(x) - std::log(x)) /
                                              std::max(1.0, std::abs(std::log(x))));
    const auto xf = static_cast<float>(std::pow(10.0, exponent(rng) / 8.0));
    worst_float =
        std::max(worst_float, static_cast<double>(std::abs(control::log(xf) - std::log(xf)) /
                                                  std::max(1.0F, std::abs(std::log(xf)))));
  }
  EXPECT_LT(worst_double, 4e-16);
  EXPECT_LT(worst_float, 3e-7);
  EXPECT_NEAR(control::log(1e-310), std::log(1e-310), 1e-12);  // subnormal input
  EXPECT_TRUE(std::isnan(control::log(-1.0F)));
  EXPECT_TRUE(std::isinf(control::log(0.0F)));
}

TEST(Numeric, ExprelIsAccurateAcrossZero) {
  for (double z : {-3.0, -0.6, -0.5, -1e-3, -1e-12, 0.0, 1e-12, 1e-4, 0.3, 0.5, 0.7, 4.0}) {
    const double want = (z == 0.0) ? 1.0 : std::expm1(z) / z;
    EXPECT_NEAR(control::exprel(z) / want, 1.0, 1e-15) << z;
    const auto zf = static_cast<float>(z);
    const double want_f =
        (zf == 0.0F) ? 1.0 : std::expm1(static_cast<double>(zf)) / static_cast<double>(zf);
    EXPECT_NEAR(static_cast<double>(control::exprel(zf)) / want_f, 1.0, 3e-7) << z;
  }
}

TEST(Numeric, IsFiniteByBitsAndClamp) {
  EXPECT_TRUE(control::is_finite(1.0F));
  EXPECT_TRUE(control::is_finite(std::numeric_limits<float>::denorm_min()));
  EXPECT_FALSE(control::is_finite(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(control::is_finite(-std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(control::is_finite(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(control::clamp(5, 0, 3), 3);
  EXPECT_EQ(control::clamp(-5, 0, 3), 0);
  EXPECT_EQ(control::clamp(2, 0, 3), 2);
}

}  // namespace

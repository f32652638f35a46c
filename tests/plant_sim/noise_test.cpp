// The plant's measurement noise: repeatable per (seed, channel, sample), unit normal in
// its first two moments, and the fast form's integer sum the same as summing in doubles.
#include "plant_sim/noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace {

using plant_sim::gaussian;
using plant_sim::gaussian_fast;
using plant_sim::mix64;
using plant_sim::NoiseChannel;

constexpr std::uint64_t kSeed = 7;
constexpr int kSamples = 200000;

// Irwin-Hall as written out: four uniforms converted and summed one by one in doubles.
double four_uniforms_in_doubles(std::uint64_t seed, NoiseChannel channel, std::uint64_t sample) {
  const std::uint64_t bits =
      mix64(seed ^ mix64(static_cast<std::uint64_t>(channel) << 56U ^ sample));
  double sum = 0.0;
  for (unsigned shift = 0; shift < 64U; shift += 16U) {
    sum += static_cast<double>((bits >> shift) & 0xFFFFU) / 65536.0;
  }
  return (sum - 2.0) * std::numbers::sqrt3;
}

TEST(Noise, TheFastFormsIntegerSumIsTheDoubleSumBitForBit) {
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    ASSERT_EQ(gaussian_fast(kSeed, NoiseChannel::phase_current, i),
              four_uniforms_in_doubles(kSeed, NoiseChannel::phase_current, i))
        << "sample " << i;
  }
}

template <typename F>
void expect_unit_normal_moments(F draw) {
  double sum = 0.0;
  double sum_sq = 0.0;
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    const double x = draw(i);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / kSamples;
  // Standard errors at 200 000 samples: 0.0022 for the mean, about 0.003 for the variance.
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / kSamples - mean * mean, 1.0, 0.015);
}

TEST(Noise, BoxMullerIsUnitNormalInMeanAndVariance) {
  expect_unit_normal_moments(
      [](std::uint64_t i) { return gaussian(kSeed, NoiseChannel::tachometer, i); });
}

TEST(Noise, TheFastFormIsUnitNormalInMeanAndVarianceAndEndsAtItsTails) {
  expect_unit_normal_moments(
      [](std::uint64_t i) { return gaussian_fast(kSeed, NoiseChannel::phase_voltage, i); });
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    ASSERT_LE(std::abs(gaussian_fast(kSeed, NoiseChannel::phase_voltage, i)),
              2.0 * std::numbers::sqrt3);
  }
}

TEST(Noise, IsAPureFunctionOfSeedChannelAndSample) {
  EXPECT_EQ(gaussian(kSeed, NoiseChannel::saw_current, 123),
            gaussian(kSeed, NoiseChannel::saw_current, 123));
  EXPECT_NE(gaussian(kSeed, NoiseChannel::saw_current, 123),
            gaussian(kSeed, NoiseChannel::armature_current, 123));
  EXPECT_NE(gaussian(kSeed, NoiseChannel::saw_current, 123),
            gaussian(kSeed + 1, NoiseChannel::saw_current, 123));
  EXPECT_NE(gaussian(kSeed, NoiseChannel::saw_current, 123),
            gaussian(kSeed, NoiseChannel::saw_current, 124));
}

}  // namespace

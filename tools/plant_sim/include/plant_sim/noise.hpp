// Deterministic measurement noise. Each value is a pure function of (seed, channel,
// sample index): a run is repeatable for a given seed however often, or in what order,
// the firmware reads its inputs.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace plant_sim {

enum class NoiseChannel : std::uint64_t {
  saw_current = 1,
  armature_current = 2,
  tachometer = 3,
  phase_current = 4,
  phase_voltage = 5,
  log_scan = 6,
};

// splitmix64: a bijective mix with good avalanche, enough for test noise.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

// Standard normal value for one sample, by Box-Muller on two hashed uniforms.
inline double gaussian(std::uint64_t seed, NoiseChannel channel, std::uint64_t sample) {
  const std::uint64_t base =
      mix64(seed ^ mix64(static_cast<std::uint64_t>(channel) << 56U ^ sample));
  const auto uniform = [](std::uint64_t bits) {
    // Through a signed integer (53 bits fit): the same value, in one conversion.
    return (static_cast<double>(static_cast<std::int64_t>(bits >> 11U)) + 0.5) *
           0x1.0p-53;  // in (0, 1)
  };
  const double u1 = uniform(base);
  const double u2 = uniform(mix64(base));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// A near-normal value at a fraction of the cost, for the waveform converter's samples
// (two a plant step): the sum of four uniforms from one hash, centred and scaled to unit
// variance (Irwin-Hall, n = 4). Its tails end at +-3.46 sigma, which for converter noise
// is what the real thing does too.
inline double gaussian_fast(std::uint64_t seed, NoiseChannel channel, std::uint64_t sample) {
  const std::uint64_t bits =
      mix64(seed ^ mix64(static_cast<std::uint64_t>(channel) << 56U ^ sample));
  // The four 16-bit uniforms summed as integers: the same sum as in doubles, exactly
  // (each is a multiple of 2^-16 far inside the 53-bit mantissa), without a chain of four
  // floating-point additions.
  const std::uint32_t counts = static_cast<std::uint32_t>(bits & 0xFFFFU) +
                               static_cast<std::uint32_t>((bits >> 16U) & 0xFFFFU) +
                               static_cast<std::uint32_t>((bits >> 32U) & 0xFFFFU) +
                               static_cast<std::uint32_t>(bits >> 48U);
  const double sum = static_cast<double>(static_cast<std::int32_t>(counts)) * (1.0 / 65536.0);
  return (sum - 2.0) * std::numbers::sqrt3;  // each uniform's variance is 1/12
}

}  // namespace plant_sim

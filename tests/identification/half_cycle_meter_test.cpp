// The half-cycle mean square (identification/half_cycle_meter.hpp), judged as its root, on
// synthetic 2 kHz waveforms, ten samples a tick: exact at 50 Hz whatever the phase, with
// odd harmonics and with the converter's offset; off the nominal frequency, what is left cancels in
// the knot watch's pairs and its two-tick derivative; lost samples give no value.
#include "identification/half_cycle_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using Meter = identification::HalfCycleMeter<float>;
using Sums = identification::TickSums<float>;

constexpr int kPerTick = 10;
constexpr double kRateHz = 2000.0;

struct Wave {
  double rms_a = 30.0;
  double mains_hz = 50.0;
  double phase_rad = 0.4;
  double third = 0.0;  // harmonics, as shares of the fundamental's amplitude
  double fifth = 0.0;
  double offset_a = 0.0;
};

double sample_a(const Wave& w, int k) {
  const double theta = 2.0 * std::numbers::pi * w.mains_hz * k / kRateHz + w.phase_rad;
  const double peak = std::numbers::sqrt2 * w.rms_a;
  return peak *
             (std::sin(theta) + w.third * std::sin(3.0 * theta) + w.fifth * std::sin(5.0 * theta)) +
         w.offset_a;
}

// The tick's sums as the caller forms them, less the offset it knows.
Sums tick_sums(const Wave& w, int tick, double known_offset_a = 0.0) {
  Sums s{0.0F, kPerTick};
  for (int k = tick * kPerTick; k < (tick + 1) * kPerTick; ++k) {
    const auto i = static_cast<float>(sample_a(w, k) - known_offset_a);
    s.current_sq_a2 += i * i;
  }
  return s;
}

// The meter's value for each of `ticks` ticks (the first is 0: no half cycle yet), the
// offset taken out as the firmware does.
std::vector<double> run(const Wave& w, int ticks) {
  Meter m;
  std::vector<double> out;
  for (int t = 0; t < ticks; ++t) {
    out.push_back(std::sqrt(static_cast<double>(m.step(tick_sums(w, t, w.offset_a)))));
  }
  return out;
}

TEST(HalfCycleMeter, IsExactEveryTickWhateverThePhase) {
  for (const double phase : {0.0, 0.4, 1.3, 2.9}) {
    Wave w;
    w.phase_rad = phase;
    const auto rms = run(w, 20);
    EXPECT_EQ(rms[0], 0.0);
    for (std::size_t t = 1; t < rms.size(); ++t) {
      EXPECT_NEAR(rms[t], 30.0, 0.01) << phase << " tick " << t;
    }
  }
}

TEST(HalfCycleMeter, CountsOddHarmonicsAndRemovesTheOffset) {
  Wave w;
  w.third = 0.1;
  w.fifth = 0.05;
  w.offset_a = 1.5;
  const double expected = 30.0 * std::sqrt(1.0 + 0.1 * 0.1 + 0.05 * 0.05);
  const auto rms = run(w, 20);
  for (std::size_t t = 1; t < rms.size(); ++t) {
    EXPECT_NEAR(rms[t], expected, 0.01) << t;
  }
}

TEST(HalfCycleMeter, OffTheNominalFrequencyThePairsAndTheirSlopeStayFlat) {
  // The knot watch takes the mean of two consecutive values and the slope between pairs a
  // tick apart, times its lag over the tick (0.15 s / 5 ms = 30): a steady load must not
  // look like a knot, whose margin is a tenth of the setpoint. What is left grows with
  // the square of the frequency's error: within EN 50160's 1 % for a grid, under 1 % of
  // the current; at an island's 2 %, under 2.5 %.
  for (const double hz : {49.0, 49.5, 50.5, 51.0}) {
    const double bound = std::abs(hz - 50.0) > 0.75 ? 0.025 : 0.01;
    Wave w;
    w.mains_hz = hz;
    const auto rms = run(w, 200);
    double worst_tick = 0.0;
    double worst_rise = 0.0;
    for (std::size_t t = 3; t < rms.size(); ++t) {
      worst_tick = std::max(worst_tick, std::abs(rms[t] - 30.0));
      const double pair = 0.5 * (rms[t] + rms[t - 1]);
      const double earlier = 0.5 * (rms[t - 1] + rms[t - 2]);
      worst_rise = std::max(worst_rise, 30.0 * std::abs(pair - earlier));
    }
    EXPECT_GT(worst_tick, 0.01) << hz << " Hz: a lone tick is off";
    EXPECT_LT(worst_rise, bound * 30.0) << hz << " Hz";
  }
}

TEST(HalfCycleMeter, AStepShowsInTheFirstTickAfterIt) {
  Meter m;
  Wave before;
  Wave after;
  after.rms_a = 36.0;
  EXPECT_EQ(m.step(tick_sums(before, 0)), 0.0F);
  EXPECT_NEAR(std::sqrt(m.step(tick_sums(before, 1))), 30.0F, 0.01F);
  // Half the window at each level (ticks 1 and 2 are a half cycle: the two quarters of
  // a sine's square have the same sum only when they are a whole half, so the step's
  // tick is judged against the mean of the squares).
  const float mixed = std::sqrt(m.step(tick_sums(after, 2)));
  EXPECT_GT(mixed, 30.5F);
  EXPECT_LT(mixed, 35.5F);
  EXPECT_NEAR(std::sqrt(m.step(tick_sums(after, 3))), 36.0F, 0.01F);
}

TEST(HalfCycleMeter, LostSamplesGiveNoValueUntilAWholeHalfCycle) {
  Meter m;
  const Wave w;
  EXPECT_EQ(m.step(tick_sums(w, 0)), 0.0F);
  EXPECT_GT(m.step(tick_sums(w, 1)), 0.0F);
  Sums short_tick = tick_sums(w, 2);
  short_tick.count = 7;  // an overrun lost three
  EXPECT_EQ(m.step(short_tick), 0.0F);
  EXPECT_EQ(m.step(tick_sums(w, 3)), 0.0F);
  EXPECT_NEAR(std::sqrt(m.step(tick_sums(w, 4))), 30.0F, 0.01F);
  m.reset();
  EXPECT_EQ(m.step(tick_sums(w, 5)), 0.0F);
  EXPECT_NEAR(std::sqrt(m.step(tick_sums(w, 6))), 30.0F, 0.01F);
  const Sums empty{0.0F, 0};
  EXPECT_EQ(m.step(empty), 0.0F);
  EXPECT_EQ(m.step(tick_sums(w, 8)), 0.0F);
}

TEST(HalfCycleMeter, AnOffsetLeftInAlternatesFromHalfCycleToHalfCycle) {
  // Why the caller takes it out: a half sine's mean is not zero, so 2 o mean(i) changes
  // sign every half cycle, and the watch's derivative, two ticks apart, doubles it.
  Wave w;
  w.offset_a = 0.1;
  Meter m;
  std::vector<double> rms;
  for (int t = 0; t < 8; ++t) {
    rms.push_back(std::sqrt(static_cast<double>(m.step(tick_sums(w, t)))));
  }
  double worst = 0.0;
  for (std::size_t t = 3; t < rms.size(); ++t) {
    worst = std::max(worst, std::abs(rms[t] - rms[t - 2]));
  }
  EXPECT_GT(worst, 0.1) << "0.1 A of offset against 30 A";
}

TEST(HalfCycleMeter, ANumberThatIsNoneGivesNoValue) {
  Meter m;
  const Wave w;
  m.step(tick_sums(w, 0));
  const Sums none{std::nanf(""), kPerTick};
  EXPECT_EQ(m.step(none), 0.0F);
  const Sums endless{std::numeric_limits<float>::infinity(), kPerTick};
  EXPECT_EQ(m.step(endless), 0.0F);
}

}  // namespace

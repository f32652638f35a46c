// True-power sensing (identification/cycle_meter.hpp) on synthetic waveforms: each cycle's
// RMS values and active current, converter offsets removed, cycles told by the voltage's
// rising crossings, and a lost voltage that gives no measurement.
#include "identification/cycle_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using Meter = identification::CycleMeter<float>;

struct Wave {
  double current_rms_a = 30.0;
  double phase_rad = 0.6;  // the current lags the voltage
  double voltage_rms_v = 381.0;
  double mains_hz = 50.0;
  double current_offset_a = 0.0;
  double voltage_offset_v = 0.0;
};

// Feeds `seconds` of 2 kHz samples; the cycles the meter closed.
std::vector<identification::CycleMeasurement<float>> run(Meter& m, const Wave& w, double seconds,
                                                         double t0 = 0.0) {
  std::vector<identification::CycleMeasurement<float>> cycles;
  const int samples = static_cast<int>(seconds * 2000.0);
  for (int k = 0; k < samples; ++k) {
    const double theta = 2.0 * std::numbers::pi * w.mains_hz * (t0 + k / 2000.0);
    const double v = std::numbers::sqrt2 * w.voltage_rms_v * std::sin(theta) + w.voltage_offset_v;
    const double i =
        std::numbers::sqrt2 * w.current_rms_a * std::sin(theta - w.phase_rad) + w.current_offset_a;
    if (m.add(static_cast<float>(i), static_cast<float>(v))) {
      cycles.push_back(m.cycle());
    }
  }
  return cycles;
}

TEST(CycleMeter, MeasuresEachCycleAndItsActiveCurrent) {
  Meter m(40);
  const Wave w;
  const auto cycles = run(m, w, 0.5, 0.0013);
  ASSERT_GE(cycles.size(), 23U) << "25 cycles, the first partial one not counted";
  for (const auto& c : cycles) {
    EXPECT_NEAR(c.current_rms_a, 30.0, 0.01);
    EXPECT_NEAR(c.voltage_rms_v, 381.0, 0.1);
    EXPECT_NEAR(c.active_current_a, 30.0 * std::cos(0.6), 0.01);
    EXPECT_NEAR(c.reactive_current_a, 30.0 * std::sin(0.6), 0.02);
    EXPECT_EQ(c.samples, 40U);
  }
}

TEST(CycleMeter, RemovesTheConvertersOffsets) {
  Meter m(40);
  Wave w;
  w.current_offset_a = 1.5;
  w.voltage_offset_v = -12.0;
  const auto cycles = run(m, w, 0.3, 0.0007);
  ASSERT_FALSE(cycles.empty());
  EXPECT_NEAR(cycles.back().current_rms_a, 30.0, 0.01);
  EXPECT_NEAR(cycles.back().active_current_a, 30.0 * std::cos(0.6), 0.01);
  // The offset itself, filtered over 50 cycles: after 15 cycles 1 - (49/50)^15 of it.
  EXPECT_NEAR(m.current_offset_a(), 1.5 * (1.0 - std::pow(49.0 / 50.0, cycles.size())), 0.01);
  run(m, w, 6.0, 0.3007);
  EXPECT_NEAR(m.current_offset_a(), 1.5, 0.01);
}

// Off-nominal mains: 49 Hz is 40.8 samples a cycle, 60 Hz 33.3; the cycles alternate in
// length and each is measured over its own samples, to within the fraction of a sample
// that a cycle does not fill.
TEST(CycleMeter, FollowsTheMainsFrequency) {
  for (const double hz : {49.0, 51.0, 60.0}) {
    Meter m(40);
    Wave w;
    w.mains_hz = hz;
    const auto cycles = run(m, w, 0.5, 0.0011);
    ASSERT_GE(cycles.size(), 20U) << hz;
    double active = 0.0;
    for (const auto& c : cycles) {
      active += static_cast<double>(c.active_current_a) / static_cast<double>(cycles.size());
    }
    EXPECT_NEAR(active, 30.0 * std::cos(0.6), 0.3) << hz;
  }
}

TEST(CycleMeter, ALostVoltageGivesNoMeasurement) {
  Meter m(40);
  Wave w;
  ASSERT_FALSE(run(m, w, 0.2).empty());
  w.voltage_rms_v = 0.0;
  // The cycle that was complete when the voltage fell is the last one measured.
  EXPECT_LE(run(m, w, 0.5, 0.2).size(), 1U);
  w.voltage_rms_v = 381.0;
  EXPECT_FALSE(run(m, w, 0.2, 0.7).empty()) << "and measures again when it is back";
}

TEST(CycleMeter, NoiseAtTheCrossingDoesNotSplitACycle) {
  Meter m(40);
  int closed = 0;
  for (int k = 0; k < 2000; ++k) {
    const double theta = 2.0 * std::numbers::pi * 50.0 * (k / 2000.0 + 0.0003);
    // A 5 V square wiggle on every sample: around each crossing the sign flips to and fro.
    const double v = std::numbers::sqrt2 * 381.0 * std::sin(theta) + ((k % 2) != 0 ? 5.0 : -5.0);
    closed += m.add(10.0F, static_cast<float>(v)) ? 1 : 0;
  }
  EXPECT_GE(closed, 48);
  EXPECT_LE(closed, 50);
}

TEST(CycleMeter, ARestartDropsTheCycleUnderWay) {
  Meter m(40);
  const Wave w;
  run(m, w, 0.1, 0.0001);
  m.restart();
  const auto cycles = run(m, w, 0.03, 0.1001);
  // The first crossing after the restart only arms the meter: at most the cycle after it.
  EXPECT_LE(cycles.size(), 1U);
}

}  // namespace

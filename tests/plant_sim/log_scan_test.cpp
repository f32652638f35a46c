// The log scanner's readings: exact without an accuracy, else each reading off the stem
// by a normal error of half the accuracy's size, the same for the same seed, and an oval
// stem read as its height and its widths.
#include "plant_sim/log_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

plant_sim::LogSpec stem(double ovality) {
  plant_sim::LogSpec log{};
  log.length_m = 4.0;
  log.entry_diameter_cm = 30.0;
  log.exit_diameter_cm = 36.0;
  log.ovality = ovality;
  return log;
}

plant_sim::SensorSpec scanner(double accuracy_cm, std::uint64_t seed) {
  plant_sim::SensorSpec s{};
  s.seed = seed;
  s.scan_accuracy_cm = accuracy_cm;
  return s;
}

TEST(LogScan, AnExactScannerReadsTheStem) {
  const plant_sim::LogScan round = plant_sim::scan_log(stem(1.0), scanner(0.0, 7));
  EXPECT_EQ(round.length_m, 4.0);
  EXPECT_EQ(round.entry_diameter_cm, 30.0);
  EXPECT_EQ(round.exit_diameter_cm, 36.0);
  EXPECT_EQ(round.entry_width_cm, 30.0);
  EXPECT_EQ(round.exit_width_cm, 36.0);
  // Taller than wide: the largest diameter is the height, the widths the scenario's.
  const plant_sim::LogScan tall = plant_sim::scan_log(stem(1.1), scanner(0.0, 7));
  EXPECT_NEAR(tall.entry_diameter_cm, 33.0, 1e-12);
  EXPECT_EQ(tall.entry_width_cm, 30.0);
  // Wider than tall: the width is the largest.
  const plant_sim::LogScan flat = plant_sim::scan_log(stem(0.9), scanner(0.0, 7));
  EXPECT_EQ(flat.exit_diameter_cm, 36.0);
  EXPECT_EQ(flat.exit_width_cm, 36.0);
}

TEST(LogScan, EachReadingErrsByHalfTheAccuracyAtOneSigma) {
  constexpr int kLogs = 4000;
  double sum[4] = {};
  double squares[4] = {};
  for (int k = 0; k < kLogs; ++k) {
    const plant_sim::LogScan s =
        plant_sim::scan_log(stem(1.1), scanner(0.6, static_cast<std::uint64_t>(k) + 1U));
    const double errors[4] = {s.entry_diameter_cm - 33.0, s.exit_diameter_cm - 39.6,
                              s.entry_width_cm - 30.0, s.exit_width_cm - 36.0};
    for (int r = 0; r < 4; ++r) {
      sum[r] += errors[r];
      squares[r] += errors[r] * errors[r];
    }
    EXPECT_EQ(s.length_m, 4.0);
  }
  for (int r = 0; r < 4; ++r) {
    const double mean = sum[r] / kLogs;
    const double sigma = std::sqrt(squares[r] / kLogs - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.02) << r;  // 4.5 standard errors of the mean
    EXPECT_NEAR(sigma, 0.3, 0.015) << r;
  }
}

TEST(LogScan, TheSameLogReadsTheSameAndItsReadingsDiffer) {
  const plant_sim::LogScan a = plant_sim::scan_log(stem(1.1), scanner(0.5, 3));
  const plant_sim::LogScan b = plant_sim::scan_log(stem(1.1), scanner(0.5, 3));
  const plant_sim::LogScan c = plant_sim::scan_log(stem(1.1), scanner(0.5, 4));
  EXPECT_EQ(a.entry_diameter_cm, b.entry_diameter_cm);
  EXPECT_EQ(a.exit_width_cm, b.exit_width_cm);
  EXPECT_NE(a.entry_diameter_cm, c.entry_diameter_cm);
  EXPECT_NE(a.entry_diameter_cm - 33.0, a.exit_diameter_cm - 39.6);
  EXPECT_NE(a.entry_width_cm - 30.0, a.entry_diameter_cm - 33.0);
}

}  // namespace

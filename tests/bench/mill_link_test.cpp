// The lines the bench sends as a mill would (bench/mill_link.hpp): the scan only where the
// mill would have one, with an oval stem's widths across the planes, as its scanner reads
// them, and the scanner's accuracy.
#include "bench/mill_link.hpp"

#include <gtest/gtest.h>

namespace {

plant_sim::Scenario log_of(double entry_cm, double exit_cm, double ovality, double first_cm) {
  plant_sim::Scenario s;
  s.log = {4.0, entry_cm, exit_cm, 1.0, {}, {}, ovality, {}, {}, {}};
  s.log.setworks = plant_sim::Setworks{first_cm, {5.0}, 0.4};
  return s;
}

TEST(MillLink, APassThroughBothEndsOnASawWithoutABladeSendsNoScan) {
  EXPECT_EQ(bench::loaded_line(log_of(30.0, 40.0, 1.0, 10.0)), "LOADED");
  EXPECT_FALSE(bench::has_partial_pass(log_of(30.0, 40.0, 1.0, 10.0).log));
}

// A plane outside one end's bark: an opening cut (small end first) or a cut that ends in
// air (large end first); either way the mill has scanned the log.
TEST(MillLink, APassOutsideOneEndsBarkSendsTheScan) {
  EXPECT_TRUE(bench::has_partial_pass(log_of(30.0, 40.0, 1.0, 16.0).log));
  EXPECT_TRUE(bench::has_partial_pass(log_of(40.0, 30.0, 1.0, 16.0).log));
  EXPECT_EQ(bench::loaded_line(log_of(30.0, 40.0, 1.0, 16.0)), "LOADED 4 30 40");
  // Its saw has no blade the bench knows: the firmware's default one must not bound it.
  EXPECT_EQ(bench::blade_settings(log_of(30.0, 40.0, 1.0, 16.0)),
            (std::vector<std::string>{"SET gullet_fill 0"}));
  EXPECT_TRUE(bench::blade_settings(log_of(30.0, 40.0, 1.0, 10.0)).empty());
}

// Taller than wide by 10 %: the largest diameters are the heights, and the widths follow.
TEST(MillLink, AnOvalStemsScanCarriesItsWidths) {
  EXPECT_EQ(bench::loaded_line(log_of(30.0, 40.0, 1.1, 16.0)), "LOADED 4 33 44 30 40");
  EXPECT_EQ(bench::pass_line("NEXT", -5.4), "NEXT -5.4");
}

// The scan comes as the scanner reads it, and the firmware learns the scanner's stated
// accuracy with it, not its errors; without a scan nothing of the scanner is sent.
TEST(MillLink, TheScanIsTheScannersAndItsAccuracyGoesWithIt) {
  plant_sim::Scenario s = log_of(30.0, 40.0, 1.0, 16.0);
  EXPECT_EQ(bench::scanner_settings(s), (std::vector<std::string>{"SET scan_tolerance_cm 0"}));
  s.sensors.scan_accuracy_cm = 0.5;
  s.sensors.seed = 1;
  EXPECT_NE(bench::loaded_line(s), "LOADED 4 30 40");
  EXPECT_EQ(bench::loaded_line(s).rfind("LOADED 4 ", 0), 0U);
  EXPECT_EQ(bench::scanner_settings(s), (std::vector<std::string>{"SET scan_tolerance_cm 0.5"}));
  EXPECT_TRUE(bench::scanner_settings(log_of(30.0, 40.0, 1.0, 10.0)).empty());
}

}  // namespace

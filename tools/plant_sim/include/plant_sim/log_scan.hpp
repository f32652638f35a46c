// The log as the mill's scanner reads it at loading: its length, and at each end its
// largest diameter and its width across the setworks' travel, each with the scanner's
// error. A two-axis shadow or laser scanner reads the stem's outline to a millimetre or
// better, but it gives a diameter for each end from a model of the outline (an ellipse
// through its shadows), and that model errs on a real stem's bumps, bark and flare far
// more: the stated accuracy per diameter, at two standard deviations (docs/plant.md).
#pragma once

#include "plant_sim/scenario.hpp"

namespace plant_sim {

struct LogScan {
  double length_m;
  double entry_diameter_cm;  // the largest across the section: its height on a stem taller
  double exit_diameter_cm;   // than wide
  double entry_width_cm;     // across the planes
  double exit_width_cm;
};

// The true stem's readings, each with its own normal error of standard deviation half
// the scanner's accuracy, drawn from the run's seed (the same log reads the same every
// run of it). The length is exact: the carriage's own travel, not the scanner, finds
// the tail (docs/firmware.md).
LogScan scan_log(const LogSpec& log, const SensorSpec& sensors);

}  // namespace plant_sim

#include "plant_sim/log_scan.hpp"

#include <algorithm>
#include <cstdint>

#include "plant_sim/noise.hpp"

namespace plant_sim {

LogScan scan_log(const LogSpec& log, const SensorSpec& sensors) {
  const double sigma_cm = 0.5 * sensors.scan_accuracy_cm;
  const auto read = [&](double true_cm, std::uint64_t reading) {
    if (!(sigma_cm > 0.0)) {
      return true_cm;
    }
    return true_cm + sigma_cm * gaussian(sensors.seed, NoiseChannel::log_scan, reading);
  };
  // The scenario's diameters are the stem's widths; an oval stem is `ovality` as tall.
  const double largest = std::max(1.0, log.ovality);
  return {log.length_m, read(largest * log.entry_diameter_cm, 0),
          read(largest * log.exit_diameter_cm, 1), read(log.entry_diameter_cm, 2),
          read(log.exit_diameter_cm, 3)};
}

}  // namespace plant_sim

#include "bench/mill_link.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plant_sim/log_scan.hpp"
#include "plant_sim/stem.hpp"

namespace bench {

std::string link_number(double v) {
  std::ostringstream out;
  out.precision(7);
  out << v;
  return out.str();
}

bool has_partial_pass(const plant_sim::LogSpec& log) {
  const double narrower_r = 0.5 * std::min(log.entry_diameter_cm, log.exit_diameter_cm);
  const std::vector<double> planes = plant_sim::pass_offsets_cm(log);
  return log.setworks && std::any_of(planes.begin(), planes.end(),
                                     [&](double s) { return std::abs(s) >= narrower_r; });
}

std::vector<std::string> blade_settings(const plant_sim::Scenario& s) {
  if (!s.saw.blade) {
    return has_partial_pass(s.log) ? std::vector<std::string>{"SET gullet_fill 0"}
                                   : std::vector<std::string>{};
  }
  const plant_sim::BladeSpec& b = *s.saw.blade;
  return {"SET blade_pitch_mm " + link_number(b.pitch_mm),
          "SET gullet_area_mm2 " + link_number(b.gullet_area_mm2),
          "SET blade_speed_m_s " + link_number(b.speed_m_s),
          "SET gullet_fill " + link_number(b.fill)};
}

namespace {

// A mill scans a log for a blade's gullets or for a pass outside one end's bark.
bool sends_scan(const plant_sim::Scenario& s) {
  return s.saw.blade || has_partial_pass(s.log);
}

}  // namespace

std::string loaded_line(const plant_sim::Scenario& s) {
  if (!sends_scan(s)) {
    return "LOADED";
  }
  const plant_sim::LogScan scan = plant_sim::scan_log(s.log, s.sensors);
  std::string line = "LOADED " + link_number(scan.length_m) + " " +
                     link_number(scan.entry_diameter_cm) + " " + link_number(scan.exit_diameter_cm);
  // Taller than wide, the widths across the planes are not the largest diameters.
  if (s.log.ovality > 1.0) {
    line += " " + link_number(scan.entry_width_cm) + " " + link_number(scan.exit_width_cm);
  }
  return line;
}

std::vector<std::string> scanner_settings(const plant_sim::Scenario& s) {
  if (!sends_scan(s)) {
    return {};
  }
  return {"SET scan_tolerance_cm " + link_number(s.sensors.scan_accuracy_cm)};
}

std::string pass_line(const std::string& command, double offset_cm) {
  return command + " " + link_number(offset_cm);
}

}  // namespace bench

// Where things are along the rails, and what the position sensors report.
//
// Rail coordinate p is the carriage position, + forward. The log lies on the carriage
// with its entry face at p + log_face_offset_m and its tail L behind that. The blade's
// cutting line is at blade_position_m, so the blade has cut
// x = p + log_face_offset_m - blade_position_m into the log. The loading and entry cams
// are fixed on the machine; the entry cam is placed for a log laid at offset 0, the
// carriage's face line.
#pragma once

namespace plant_sim {

struct CarriageGeometry {
  double loading_position_m = 0.0;         // the loading deck
  double log_face_offset_m = 0.0;          // where the log\'s entry face lies on the carriage
  double blade_position_m = 2.5;           // cutting line
  double entry_gap_m = 0.15;               // entry point: log face this far before the blade
  double position_sensor_band_m = 0.02;    // +- window of the loading and entry cams
  double face_beam_before_blade_m = 0.02;  // photocell just upstream of the blade
  double tail_warning_m = 0.40;            // tail sensor: tail this close to leaving
  double reverse_limit_m = -0.30;
  double forward_limit_margin_m = 0.30;  // beyond blade + longest log
  double end_stop_overtravel_m = 0.80;   // hard stops beyond each limit switch (docs/plant.md)

  double entry_position_m() const { return blade_position_m - entry_gap_m; }
  double forward_limit_m(double max_log_length_m) const {
    return blade_position_m + max_log_length_m + forward_limit_margin_m;
  }
  double cut_position_m(double carriage_m) const {
    return carriage_m + log_face_offset_m - blade_position_m;
  }
};

struct PositionSensors {
  bool at_loading = false;
  bool at_entry = false;
  bool log_face_at_blade = false;  // the log covers the photocell at the blade
  bool tail_at_blade = false;      // the tail is within tail_warning_m of leaving the blade
  bool forward_limit = false;
  bool reverse_limit = false;
};

inline PositionSensors position_sensors(const CarriageGeometry& g, double carriage_m,
                                        double log_length_m, double max_log_length_m) {
  const double x = g.cut_position_m(carriage_m);
  const double beam_x = -g.face_beam_before_blade_m;  // the beam in cut coordinates
  PositionSensors s;
  s.at_loading = carriage_m >= g.loading_position_m - g.position_sensor_band_m &&
                 carriage_m <= g.loading_position_m + g.position_sensor_band_m;
  s.at_entry = carriage_m >= g.entry_position_m() - g.position_sensor_band_m &&
               carriage_m <= g.entry_position_m() + g.position_sensor_band_m;
  s.log_face_at_blade = x >= beam_x && x <= beam_x + log_length_m;
  s.tail_at_blade = x >= log_length_m - g.tail_warning_m && x <= log_length_m;
  s.forward_limit = carriage_m >= g.forward_limit_m(max_log_length_m);
  s.reverse_limit = carriage_m <= g.reverse_limit_m;
  return s;
}

}  // namespace plant_sim

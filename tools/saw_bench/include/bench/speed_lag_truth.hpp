// The plant's true T_N, for judging what the firmware identified: the 63 % time of the
// closed speed loop, measured on a copy of this run's carriage drive with its moving
// mass, closed by a speed PI with the gains the firmware is set to (read over the link)
// at the 5 ms period, on the speed through the board's tachometer filter. The reference
// steps by 10 % from the entry feed once the carriage has settled there. This is a
// measurement on the plant, not the firmware's model: the drive's armature, its current
// loop, its friction and its current limit are all in it.
#pragma once

#include "plant_sim/drive.hpp"
#include "plant_sim/scenario.hpp"

namespace bench {

struct SpeedPiGains {
  double gain_a_per_rpm;
  double integral_time_s;
};

// 0 when the loop does not reach 63 % within a second (a drive that cannot follow).
double true_speed_lag_s(const plant_sim::DriveParameters& drive, double moving_mass_kg,
                        const SpeedPiGains& pi, double entry_speed_rpm, double tach_filter_s);

// The lag the firmware's entry fit sees on this saw: the 63 % time of the motor's active
// current (what a linear load measure follows) when the cut steps from idle to the
// entry's load, on a copy of the run's saw with the ripple off. The induction motor's
// torque curve makes it shorter than the T_j at the rating (docs/plant.md). 0 when the
// saw is the first-order one, or the step does not settle within two seconds.
double true_entry_lag_s(const plant_sim::SawSpec& saw, double entry_cut_a);

}  // namespace bench

// The whole log's geometry (tools/scenarios/README.md, "The whole log"): the stem's
// elliptic cross-section along its taper, the setworks' cutting planes, the height each
// plane cuts, the hardness across the stem, and where each whorl's branches cross each
// plane.
//
// Coordinates: x along the log from the entry face, y across it towards the blade's side
// (the setworks' travel), z up. The pith is the line y = z = 0. A cutting plane is y = s;
// the setworks moves the log so that s falls from pass to pass.
#pragma once

#include <cstddef>
#include <vector>

#include "plant_sim/scenario.hpp"

namespace plant_sim {

// The cutting planes' offsets from the pith [cm], one a pass: the setworks' first offset,
// then each board and the kerf closer; a log without setworks has the one plane s = 0.
std::vector<double> pass_offsets_cm(const LogSpec& log);

// The stem's half-width (y) and half-height (z) at x [cm].
struct Section {
  double half_width_cm;
  double half_height_cm;
};
Section section_at(const LogSpec& log, double x_m);

// Half the chord the plane y = s cuts through the section: the cut's height is twice it,
// 0 where the plane misses the stem.
double half_chord_cm(const Section& c, double offset_cm);

// The radial hardness at the normalised radius r (0 at the pith, 1 at the bark),
// linear between the points and held beyond them; 1 without points.
double radial_factor(const LogSpec& log, double share);

// The integral of the radial hardness over the cut's height [cm]: the cut's effective
// height. Without radial hardness it is the height itself.
double hardness_height_cm(const LogSpec& log, const Section& c, double offset_cm);

// Where a branch crosses a plane: the knot's section there is an ellipse in (x, z).
struct BranchCrossing {
  double at_m;       // its centre along the log
  double z_cm;       // and up the cut
  double axis_x[2];  // its semi-axes [cm], each as a vector in (x, z)
  double axis_z[2];
  double extra_hardness;  // the knot's hardness less the wood's it replaces
  double half_length_m;   // its half-extent along x
};

// The crossings of every branch of every whorl with the plane y = s, within the stem. The
// section of a branch within kMinCrossingDeg of the plane is taken as long as at that
// angle (along the plane it would otherwise be unbounded).
inline constexpr double kMinCrossingDeg = 15.0;
std::vector<BranchCrossing> branch_crossings(const LogSpec& log, double offset_cm);

// The height the knot's section takes up at x, within the cut's chord [cm].
double crossing_height_cm(const BranchCrossing& k, double x_m, double half_chord);

// The section's area on the carriage's side of the plane y = s (y < s) [cm^2].
double area_below_cm2(const Section& c, double offset_cm);

}  // namespace plant_sim

// The load law of tools/scenarios/README.md along one cut of a log. The single-pass law,
//   D(x) = entry + (exit - entry) x / L,  H(x) = hardness * profile(x) * knot factors,
//   K_j(x) = kappa H(x) D(x)  [A/rpm],  and K_j = 0 outside [0, L],
// is the cut through the pith; a whole log (stem.hpp) has a cut per pass, each with
//   K_j(x) = kappa H(x) (integral over the cut's height of the radial hardness
//            + the branches' knots crossing it, each its hardness less the wood's times
//              the height it takes up),
// which is the single-pass law for a round stem cut through the pith without radial
// hardness or whorls. A whole log's cut is tabulated every millimetre at construction.
#pragma once

#include <cstddef>
#include <vector>

#include "plant_sim/scenario.hpp"

namespace plant_sim {

class LogProfile {
 public:
  // The cut of pass `pass` (0 the first); a pass beyond the setworks' is the last one.
  LogProfile(const LogSpec& log, double load_coefficient_a_per_rpm_cm, std::size_t pass = 0);

  static std::size_t passes(const LogSpec& log);
  std::size_t pass() const { return pass_; }
  double offset_cm() const { return offset_cm_; }  // the cutting plane's from the pith

  double length_m() const { return log_.length_m; }
  double diameter_cm(double x_m) const;
  // The height this pass cuts at x: the diameter for the single-pass law.
  double cut_height_cm(double x_m) const;
  double hardness(double x_m) const;
  // Zero outside [0, L]: the blade is not in the wood.
  double kj_a_per_rpm(double x_m) const;
  bool in_wood(double x_m) const { return x_m >= 0.0 && x_m <= log_.length_m; }
  // Where this pass's plane enters the wood: 0 where it cuts the entry face, further
  // along where it lies outside the entry end (a tapered log's opening cuts).
  double wood_from_m() const { return wood_from_m_; }
  // Where it leaves the wood: L where it cuts the exit face, short of it where it lies
  // outside the exit end (a log that narrows towards it). The board is through there.
  double wood_to_m() const { return wood_to_m_; }
  // How much harder than its clear wood the cut is at x for its knots (axial knots and
  // branches crossing the plane): K_j with them over K_j without, less 1; 0 in clear wood
  // and outside the log.
  double knot_excess(double x_m) const;

  // Every x in [0, L] where K_j is not smooth, sorted, 0 and L included: the knot edges
  // and the hardness profile's points (and a whole log's branch sections' ends). Between
  // two of them K_j is a quadratic in x, or smooth on a whole log.
  std::vector<double> breakpoints_m() const;
  // Largest K_j over the log (knots included or not), on a 1 mm grid plus every knot edge.
  double max_kj_a_per_rpm(bool with_knots) const;
  // Volume on the carriage while this pass is cut (all of it for the first), for the
  // carriage's moving mass.
  double volume_m3() const;

 private:
  double profile_factor(double x_m) const;
  double knot_factor(double x_m) const;
  void tabulate();
  double table_at(const std::vector<double>& table, double x_m) const;

  LogSpec log_;
  double kappa_;
  std::size_t pass_;
  double offset_cm_ = 0.0;
  double previous_offset_cm_ = 0.0;  // the plane before this pass's: the log's side then
  double step_m_ = 0.0;              // the tables' spacing; 0 for the single-pass law
  std::vector<double> kj_;           // with the branches' knots
  std::vector<double> wood_kj_;      // without them, nor the axial knots
  std::vector<double> crossing_edges_m_;
  double wood_from_m_ = 0.0;
  double wood_to_m_ = 0.0;
};

}  // namespace plant_sim

#include "plant_sim/stem.hpp"

#include "plant_sim/held_linear.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plant_sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Midpoints across the chord for the radial hardness: it is linear in pieces of the
// radius, so 64 put the integral within 0.1 % for any profile the loader accepts.
constexpr int kHeightSamples = 64;

}  // namespace

std::vector<double> pass_offsets_cm(const LogSpec& log) {
  if (!log.setworks) {
    return {0.0};
  }
  std::vector<double> offsets = {log.setworks->first_offset_cm};
  for (const double board_cm : log.setworks->boards_cm) {
    offsets.push_back(offsets.back() - board_cm - log.setworks->kerf_cm);
  }
  return offsets;
}

Section section_at(const LogSpec& log, double x_m) {
  const double x = std::clamp(x_m, 0.0, log.length_m);
  const double d =
      log.entry_diameter_cm + (log.exit_diameter_cm - log.entry_diameter_cm) * x / log.length_m;
  return {0.5 * d, 0.5 * d * log.ovality};
}

double half_chord_cm(const Section& c, double offset_cm) {
  const double u = offset_cm / c.half_width_cm;
  return std::abs(u) < 1.0 ? c.half_height_cm * std::sqrt(1.0 - u * u) : 0.0;
}

double radial_factor(const LogSpec& log, double share) {
  return held_linear(log.radial_hardness, &RadialPoint::at_share, share);
}

double hardness_height_cm(const LogSpec& log, const Section& c, double offset_cm) {
  const double half = half_chord_cm(c, offset_cm);
  if (log.radial_hardness.empty() || half <= 0.0) {
    return 2.0 * half;
  }
  const double dz = 2.0 * half / kHeightSamples;
  const double y = offset_cm / c.half_width_cm;
  double sum = 0.0;
  for (int i = 0; i < kHeightSamples; ++i) {
    const double z = (-half + (i + 0.5) * dz) / c.half_height_cm;
    sum += radial_factor(log, std::sqrt(y * y + z * z)) * dz;
  }
  return sum;
}

std::vector<BranchCrossing> branch_crossings(const LogSpec& log, double offset_cm) {
  std::vector<BranchCrossing> out;
  const double min_across = std::sin(kMinCrossingDeg * kDegree);
  for (const Whorl& w : log.whorls) {
    for (const Branch& b : w.branches) {
      const double rise = b.rise_deg * kDegree;
      const double azimuth = b.azimuth_deg * kDegree;
      const double ux = std::sin(rise);
      const double uy = std::cos(rise) * std::cos(azimuth);
      const double uz = std::cos(rise) * std::sin(azimuth);
      if (uy == 0.0 && offset_cm != 0.0) {
        continue;  // it runs along the plane, beside it
      }
      const double t_cm = uy == 0.0 ? 0.0 : offset_cm / uy;  // along the branch from the pith
      if (t_cm < 0.0) {
        continue;  // it grows away from this side of the stem
      }
      const double x_m = w.at_m + 0.01 * t_cm * ux;
      const double z_cm = t_cm * uz;
      if (x_m < 0.0 || x_m > log.length_m) {
        continue;
      }
      const Section c = section_at(log, x_m);
      const double y = offset_cm / c.half_width_cm;
      const double z = z_cm / c.half_height_cm;
      const double share = std::sqrt(y * y + z * z);
      if (share >= 1.0) {
        continue;  // the branch has left the stem before this plane
      }
      // The cylinder's section: across the branch its diameter, along it that over the
      // crossing's sine.
      const double radius_cm = 0.5 * b.diameter_cm;
      const double in_plane = std::sqrt(ux * ux + uz * uz);
      const double ex = in_plane > 1e-9 ? ux / in_plane : 1.0;
      const double ez = in_plane > 1e-9 ? uz / in_plane : 0.0;
      const double a_cm = radius_cm / std::max(std::abs(uy), min_across);
      BranchCrossing k{};
      k.at_m = x_m;
      k.z_cm = z_cm;
      k.axis_x[0] = a_cm * ex;
      k.axis_z[0] = a_cm * ez;
      k.axis_x[1] = -radius_cm * ez;
      k.axis_z[1] = radius_cm * ex;
      k.extra_hardness = b.hardness - radial_factor(log, share);
      k.half_length_m = 0.01 * std::hypot(k.axis_x[0], k.axis_x[1]);
      out.push_back(k);
    }
  }
  return out;
}

double crossing_height_cm(const BranchCrossing& k, double x_m, double half_chord) {
  // Points (X, Z) from the centre with (p X + q Z)^2 + (m X + n Z)^2 <= 1, the rows of the
  // inverse of the axes' matrix: a quadratic in Z for the X of this x.
  const double ax = k.axis_x[0];
  const double az = k.axis_z[0];
  const double bx = k.axis_x[1];
  const double bz = k.axis_z[1];
  const double det = ax * bz - bx * az;
  if (!(std::abs(det) > 0.0)) {
    return 0.0;
  }
  const double p = bz / det;
  const double q = -bx / det;
  const double m = -az / det;
  const double n = ax / det;
  const double x_cm = 100.0 * (x_m - k.at_m);
  const double qa = q * q + n * n;
  const double qb = 2.0 * (p * q + m * n) * x_cm;
  const double qc = (p * p + m * m) * x_cm * x_cm - 1.0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(disc > 0.0)) {
    return 0.0;
  }
  const double root = std::sqrt(disc);
  const double low = k.z_cm + (-qb - root) / (2.0 * qa);
  const double high = k.z_cm + (-qb + root) / (2.0 * qa);
  return std::max(0.0, std::min(high, half_chord) - std::max(low, -half_chord));
}

double area_below_cm2(const Section& c, double offset_cm) {
  const double u = std::clamp(offset_cm / c.half_width_cm, -1.0, 1.0);
  // The unit circle's segment beyond y = u is acos u - u sqrt(1 - u^2).
  const double beyond = std::acos(u) - u * std::sqrt(1.0 - u * u);
  return c.half_width_cm * c.half_height_cm * (std::numbers::pi - beyond);
}

}  // namespace plant_sim

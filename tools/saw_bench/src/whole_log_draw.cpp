#include "bench/whole_log_draw.hpp"

#include <algorithm>

#include "bench/random.hpp"

namespace bench {
namespace {

constexpr double kUnit[2] = {0.0, 1.0};
constexpr double kEdgeShare = 0.05;  // each radial change ramps over this share of the radius

// Heart rot (some logs), heartwood, sapwood, a frozen shell (some logs), from the pith out;
// the points rise strictly.
void draw_radial(Random& rng, const WholeLogRanges& r, plant_sim::LogSpec& log) {
  auto& p = log.radial_hardness;
  if (rng.uniform(kUnit) < r.rot_share) {
    const double to = rng.uniform(r.rot_to_share);
    const double factor = rng.uniform(r.rot_factor);
    p.push_back({0.0, factor});
    p.push_back({to, factor});
    p.push_back({to + kEdgeShare, 1.0});
  } else {
    p.push_back({0.0, 1.0});
  }
  const double sapwood_from = rng.uniform(r.sapwood_from_share);
  const double sapwood = rng.uniform(r.sapwood_factor);
  p.push_back({sapwood_from, 1.0});
  p.push_back({sapwood_from + kEdgeShare, sapwood});
  if (rng.uniform(kUnit) < r.frozen_share) {
    const double from = std::max(rng.uniform(r.frozen_from_share), sapwood_from + 2.0 * kEdgeShare);
    const double frozen = rng.uniform(r.frozen_factor);
    p.push_back({from, sapwood});
    p.push_back({std::min(from + kEdgeShare, 0.99), frozen});
    p.push_back({1.0, frozen});
  } else {
    p.push_back({1.0, sapwood});
  }
}

void draw_whorls(Random& rng, bool butt_first, const WholeLogRanges& r, plant_sim::LogSpec& log) {
  const double half_spacing[2] = {0.5 * r.whorl_spacing_m[0], 0.5 * r.whorl_spacing_m[1]};
  const double sign = butt_first ? 1.0 : -1.0;  // the top is the small end
  const double jitter[2] = {-r.azimuth_jitter_deg, r.azimuth_jitter_deg};
  double at = rng.uniform(half_spacing);
  while (at < log.length_m) {
    plant_sim::Whorl w{at, {}};
    const int n = r.branches[0] + rng.below(r.branches[1] - r.branches[0] + 1);
    const double turn = 360.0 * rng.uniform(kUnit);
    for (int i = 0; i < n; ++i) {
      double azimuth = turn + 360.0 * i / n + rng.uniform(jitter);
      azimuth -= 360.0 * static_cast<int>(azimuth / 360.0);
      azimuth = azimuth < 0.0 ? azimuth + 360.0 : azimuth;
      w.branches.push_back({std::min(azimuth, 359.999), sign * rng.uniform(r.rise_deg),
                            rng.uniform(r.branch_diameter_cm), rng.uniform(r.branch_hardness)});
    }
    log.whorls.push_back(w);
    at += rng.uniform(r.whorl_spacing_m);
  }
}

// From inside the bark at the narrower end on the blade's side (or, for a share of the
// logs, the wider end), board after board, to no nearer that end's bark on the far side
// than last_inside_cm.
void draw_setworks(Random& rng, bool from_wide, const WholeLogRanges& r, plant_sim::LogSpec& log) {
  const double half_cm = 0.5 * (from_wide ? std::max(log.entry_diameter_cm, log.exit_diameter_cm)
                                          : std::min(log.entry_diameter_cm, log.exit_diameter_cm));
  plant_sim::Setworks s{half_cm - rng.uniform(r.opening_inside_cm), {}, rng.uniform(r.kerf_cm)};
  double plane_cm = s.first_offset_cm;
  while (static_cast<int>(s.boards_cm.size()) + 1 < r.passes_max) {
    const double board = rng.uniform(r.board_cm);
    if (plane_cm - board - s.kerf_cm < -(half_cm - r.last_inside_cm)) {
      break;
    }
    plane_cm -= board + s.kerf_cm;
    s.boards_cm.push_back(board);
  }
  log.setworks = s;
}

}  // namespace

void draw_whole_log(std::uint64_t stream_seed, bool butt_first, const WholeLogRanges& ranges,
                    plant_sim::LogSpec& log) {
  Random rng(stream_seed);
  log.knots.clear();
  log.ovality = rng.uniform(ranges.ovality);
  draw_radial(rng, ranges, log);
  draw_whorls(rng, butt_first, ranges, log);
  // Which end's bark sets the planes comes from a stream of its own: the choice moves no
  // other draw, so a log set from the narrower end is the same log either way.
  constexpr std::uint64_t kSideStream = 0x51DE;
  Random side(stream_seed ^ kSideStream);
  draw_setworks(rng, side.uniform(kUnit) < ranges.wide_end_share, ranges, log);
}

}  // namespace bench

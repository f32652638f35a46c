// A population's whole logs (tools/scenarios/README.md, "The whole log"): a slightly oval
// stem, sapwood softer than the heartwood (some frozen at the shell, some rotten at the
// heart), whorls of branches at intervals up the stem, and a setworks that opens near the
// bark at the narrower end (or, for some logs, the wider) and takes boards to near the
// bark on the far side.
// docs/bench.md gives the distributions and the reasoning.
#pragma once

#include <cstdint>

#include "plant_sim/scenario.hpp"

namespace bench {

struct WholeLogRanges {
  double ovality[2] = {1.0, 1.15};
  double sapwood_from_share[2] = {0.6, 0.85};  // of the radius, where the sapwood begins
  double sapwood_factor[2] = {0.8, 1.0};
  double frozen_share = 0.2;  // of the logs, a frozen shell
  double frozen_from_share[2] = {0.8, 0.95};
  double frozen_factor[2] = {1.3, 1.8};
  double rot_share = 0.1;  // of the logs, heart rot
  double rot_to_share[2] = {0.15, 0.35};
  double rot_factor[2] = {0.3, 0.7};
  double whorl_spacing_m[2] = {0.4, 1.0};
  int branches[2] = {3, 6};
  double branch_diameter_cm[2] = {1.5, 5.0};
  double branch_hardness[2] = {2.0, 3.2};
  double rise_deg[2] = {20.0, 45.0};         // towards the top, the small end
  double azimuth_jitter_deg = 15.0;          // about even spacing round the stem
  double opening_inside_cm[2] = {2.0, 4.0};  // the first plane inside the chosen end's bark
  // Of the logs, those whose planes are set from the wider end's bark: on a tapered log
  // the outer ones lie outside the narrower end's, so they meet the wood partway along
  // (small end first) or leave it (butt first). The rest are set from the narrower end's.
  double wide_end_share = 0.25;
  double board_cm[2] = {2.5, 5.0};
  double kerf_cm[2] = {0.3, 0.45};
  double last_inside_cm = 3.0;  // no plane nearer the bark on the far side than this
  int passes_max = 10;
  // The scanner a mill that saws in passes plans them from (plant_sim/log_scan.hpp).
  double scan_accuracy_cm = 0.5;
};

// Draws the whole log's keys into `log` from a stream of its own (stream_seed), and takes
// its scattered knots out: a whole log's knots are its whorls' branches. butt_first: the
// large end enters the blade first, so the branches rise towards the exit face. The keys
// are within the scenario loader's ranges.
void draw_whole_log(std::uint64_t stream_seed, bool butt_first, const WholeLogRanges& ranges,
                    plant_sim::LogSpec& log);

}  // namespace bench

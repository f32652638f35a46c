// The hardness a log has beyond its base and its scattered knots, as mills meet it: soft
// stretches (heart rot, sapwood), hard bands (frozen wood, compression wood), a butt swell,
// each entered and left over a ramp; and whorls of knots close together. docs/bench.md
// gives the distributions and the reasoning.
#pragma once

#include <cstdint>

#include "plant_sim/scenario.hpp"

namespace bench {

struct LogFeatureRanges {
  int stretches_max = 2;                 // soft stretches and hard bands, 0 to this many
  double soft_share = 0.5;               // of those, the share that is soft
  double soft_factor[2] = {0.3, 0.8};    // rot, sapwood
  double soft_length_m[2] = {0.1, 1.5};  // the plateau
  double hard_factor[2] = {1.2, 2.5};    // compression wood, frozen wood
  double hard_length_m[2] = {0.05, 1.0};
  double ramp_m[2] = {0.05, 0.5};      // each edge
  double gap_m = 0.05;                 // between two stretches
  double butt_swell_share = 0.3;       // of the logs, at whichever face the butt is
  double butt_factor[2] = {1.2, 1.6};  // the flare's denser wood
  double butt_length_m[2] = {0.2, 0.8};
  double whorl_share = 0.3;  // logs with one whorl of knots
  int whorl_knots[2] = {3, 5};
  double whorl_knot_length_m[2] = {0.03, 0.08};
  double whorl_gap_m[2] = {0.02, 0.10};  // between the whorl's knots
  double whorl_factor[2] = {1.3, 2.2};
};

// Draws the log's hardness profile and adds a whorl to its knots, from a stream of its
// own (stream_seed), so the rest of the log is what it would be without them. butt_first:
// the large end enters the blade first. The profile's points rise strictly and lie in
// [0, length_m]; no two knots overlap.
void draw_log_features(std::uint64_t stream_seed, bool butt_first, const LogFeatureRanges& ranges,
                       plant_sim::LogSpec& log);

}  // namespace bench

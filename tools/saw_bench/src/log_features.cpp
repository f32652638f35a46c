#include "bench/log_features.hpp"

#include <algorithm>
#include <vector>

#include "bench/random.hpp"

namespace bench {
namespace {

constexpr int kTries = 100;  // draws that overlap are drawn again, this many times at most
constexpr double kUnit[2] = {0.0, 1.0};

// A stretch of other hardness over [start_m, end_m], its ramps included. A ramp of zero
// is a stretch that begins (or ends) at a face of the log.
struct Stretch {
  double start_m;
  double end_m;
  double factor;
  double ramp_in_m;
  double ramp_out_m;
};

bool clear_of(const std::vector<Stretch>& placed, double start_m, double end_m, double gap_m) {
  return std::none_of(placed.begin(), placed.end(), [&](const Stretch& s) {
    return start_m < s.end_m + gap_m && s.start_m < end_m + gap_m;
  });
}

// The butt's flare, at whichever face the butt is: from the face, the plateau, then a ramp
// back to the log's own hardness.
void draw_butt_swell(Random& rng, bool butt_first, const LogFeatureRanges& r, double length_m,
                     std::vector<Stretch>& placed) {
  const double factor = rng.uniform(r.butt_factor);
  const double plateau = rng.uniform(r.butt_length_m);
  const double ramp = rng.uniform(r.ramp_m);
  if (plateau + ramp > 0.5 * length_m) {
    return;  // a flare takes the butt's end, not half the log
  }
  if (butt_first) {
    placed.push_back({0.0, plateau + ramp, factor, 0.0, ramp});
  } else {
    placed.push_back({length_m - plateau - ramp, length_m, factor, ramp, 0.0});
  }
}

void draw_stretches(Random& rng, const LogFeatureRanges& r, double length_m,
                    std::vector<Stretch>& placed) {
  const int wanted = rng.below(r.stretches_max + 1);
  for (int k = 0, tries = 0; k < wanted && tries < kTries; ++tries) {
    const bool soft = rng.uniform(kUnit) < r.soft_share;
    const double factor = rng.uniform(soft ? r.soft_factor : r.hard_factor);
    const double plateau = rng.uniform(soft ? r.soft_length_m : r.hard_length_m);
    const double ramp_in = rng.uniform(r.ramp_m);
    const double ramp_out = rng.uniform(r.ramp_m);
    const double width = ramp_in + plateau + ramp_out;
    if (width >= length_m) {
      continue;
    }
    const double span[2] = {0.0, length_m - width};
    const double start = rng.uniform(span);
    if (clear_of(placed, start, start + width, r.gap_m)) {
      placed.push_back({start, start + width, factor, ramp_in, ramp_out});
      ++k;
    }
  }
}

std::vector<plant_sim::HardnessPoint> profile_of(std::vector<Stretch> placed) {
  std::sort(placed.begin(), placed.end(),
            [](const Stretch& a, const Stretch& b) { return a.start_m < b.start_m; });
  std::vector<plant_sim::HardnessPoint> points;
  for (const Stretch& s : placed) {
    if (s.ramp_in_m > 0.0) {
      points.push_back({s.start_m, 1.0});
    }
    points.push_back({s.start_m + s.ramp_in_m, s.factor});
    points.push_back({s.end_m - s.ramp_out_m, s.factor});
    if (s.ramp_out_m > 0.0) {
      points.push_back({s.end_m, 1.0});
    }
  }
  return points;
}

// A whorl: a few branches from one node, their knots a few centimetres apart along the cut.
void draw_whorl(Random& rng, const LogFeatureRanges& r, plant_sim::LogSpec& log) {
  const int count = r.whorl_knots[0] + rng.below(r.whorl_knots[1] - r.whorl_knots[0] + 1);
  std::vector<plant_sim::Knot> whorl;
  double span = 0.0;
  for (int k = 0; k < count; ++k) {
    span += k == 0 ? 0.0 : rng.uniform(r.whorl_gap_m);
    const double length = rng.uniform(r.whorl_knot_length_m);
    whorl.push_back({span, length, rng.uniform(r.whorl_factor)});
    span += length;
  }
  if (span >= log.length_m) {
    return;
  }
  const double room[2] = {0.0, log.length_m - span};
  for (int tries = 0; tries < kTries; ++tries) {
    const double at = rng.uniform(room);
    const bool clear = std::none_of(log.knots.begin(), log.knots.end(), [&](const auto& o) {
      return at < o.at_m + o.length_m && o.at_m < at + span;
    });
    if (clear) {
      for (plant_sim::Knot& k : whorl) {
        k.at_m += at;
        log.knots.push_back(k);
      }
      std::sort(log.knots.begin(), log.knots.end(),
                [](const plant_sim::Knot& a, const plant_sim::Knot& b) { return a.at_m < b.at_m; });
      return;
    }
  }
}

}  // namespace

void draw_log_features(std::uint64_t stream_seed, bool butt_first, const LogFeatureRanges& ranges,
                       plant_sim::LogSpec& log) {
  Random rng(stream_seed);
  std::vector<Stretch> placed;
  if (rng.uniform(kUnit) < ranges.butt_swell_share) {
    draw_butt_swell(rng, butt_first, ranges, log.length_m, placed);
  }
  draw_stretches(rng, ranges, log.length_m, placed);
  log.hardness_profile = profile_of(placed);
  if (rng.uniform(kUnit) < ranges.whorl_share) {
    draw_whorl(rng, ranges, log);
  }
}

}  // namespace bench

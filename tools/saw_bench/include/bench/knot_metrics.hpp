// A run's figures at its knots (docs/bench.md, "Knots, and knots remembered"), where a
// preview of the next pass is judged: the whole run's overcurrent mixes the knots with
// the clear wood's steady error, which no preview changes.
#pragma once

#include <cstddef>
#include <vector>

#include "plant_sim/log_profile.hpp"

namespace bench {

struct Sample;
struct RunLimits;

// K_j this much over the clear wood's is a knot; knots closer than kKnotMergeM along the
// log (a whorl's branches in one plane) are one.
inline constexpr double kKnotExcess = 0.05;
inline constexpr double kKnotMergeM = 0.05;
// A knot's load is judged from the blade's arrival at it to this many load lags after it
// has left it: the current follows K_j n through that lag, 95 % of the way in three.
inline constexpr double kKnotTailLags = 3.0;
// A knot of a later pass is remembered when the pass before cut one within this distance
// along the log: the branches of a whorl cross successive planes a few centimetres apart
// (tools/scenarios/README.md, "Whole logs").
inline constexpr double kRememberedWithinM = 0.10;

struct KnotEvent {
  double from_m = 0.0;  // where the cut's K_j is over its clear wood's by kKnotExcess
  double to_m = 0.0;
  double excess = 0.0;           // the largest, K_j over the clear wood's less 1
  double peak_a = 0.0;           // the true load current's highest over its span and tail
  double overcurrent_a_s = 0.0;  // the integral over the limit there
  bool reached = false;          // the blade got to it
};

// The knots of a cut, from a 1 mm scan of its K_j: merged, in order along the log.
std::vector<KnotEvent> knot_spans(const plant_sim::LogProfile& log);

// Each knot's peak and overcurrent over samples start..last of the trace, each sample
// counted for one knot at most (the first whose span and tail it falls in).
void judge_knots(const std::vector<Sample>& trace, std::size_t start, std::size_t last,
                 const RunLimits& limits, std::vector<KnotEvent>& knots);

// Whether the pass before cut a knot within kRememberedWithinM of k.
bool remembered(const KnotEvent& k, const std::vector<KnotEvent>& before);

// A set of knots taken together: how many the blade reached, the highest peak, the
// overcurrent summed.
struct KnotTotals {
  std::size_t count = 0;
  double peak_a = 0.0;
  double overcurrent_a_s = 0.0;
  void add(const KnotEvent& k);
  void add(const KnotTotals& t);
};

}  // namespace bench

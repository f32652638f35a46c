#include "bench/knot_report.hpp"

#include <algorithm>

namespace bench {

KnotTotals remembered_knots(const Metrics& pass, const Metrics& before) {
  std::vector<KnotEvent> met;
  for (const KnotEvent& k : before.knots) {
    if (k.reached) {
      met.push_back(k);
    }
  }
  KnotTotals t;
  for (const KnotEvent& k : pass.knots) {
    if (remembered(k, met)) {
      t.add(k);
    }
  }
  return t;
}

LaterPasses later_passes(const std::vector<RunResult>& passes) {
  LaterPasses l;
  for (std::size_t k = 1; k < passes.size(); ++k) {
    const Metrics& m = passes[k].metrics;
    ++l.passes;
    l.cut_time_s += m.cut_time_s;
    l.oracle_cut_time_s += m.oracle_cut_time_s;
    for (const KnotEvent& e : m.knots) {
      l.knots.add(e);
    }
    l.remembered.add(remembered_knots(m, passes[k - 1].metrics));
    if (passes[k].floor_computed) {
      // The floor cut the same plane: its knots are this pass's, judged on its trace.
      l.floor_remembered.add(remembered_knots(passes[k].floor, passes[k - 1].metrics));
    }
  }
  l.throughput_ratio = l.cut_time_s > 0.0 ? l.oracle_cut_time_s / l.cut_time_s : 0.0;
  return l;
}

nlohmann::json knots_json(const KnotTotals& k) {
  return {{"count", k.count}, {"peak_a", k.peak_a}, {"overcurrent_a_s", k.overcurrent_a_s}};
}

nlohmann::json later_passes_json(const LaterPasses& l) {
  return {{"passes", l.passes},
          {"cut_time_s", l.cut_time_s},
          {"oracle_cut_time_s", l.oracle_cut_time_s},
          {"throughput_ratio", l.throughput_ratio},
          {"knots", knots_json(l.knots)},
          {"remembered_knots", knots_json(l.remembered)},
          {"floor_remembered_knots", knots_json(l.floor_remembered)}};
}

}  // namespace bench

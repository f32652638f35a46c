#include "bench/knot_report.hpp"

#include <algorithm>
#include <iterator>

#include "bench/preview_floor.hpp"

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

namespace {

// The preview floors of the passes from the second on, window by window; none unless
// every one of those passes has them.
std::vector<PreviewFloorTotals> preview_floor_totals(const std::vector<RunResult>& passes) {
  constexpr std::size_t kWindows = std::size(kPreviewPlans);
  const bool all =
      passes.size() > 1 && std::all_of(passes.begin() + 1, passes.end(), [](const RunResult& r) {
        return r.preview_floors.size() == kWindows;
      });
  if (!all) {
    return {};
  }
  std::vector<PreviewFloorTotals> totals(kWindows);
  for (std::size_t w = 0; w < kWindows; ++w) {
    PreviewFloorTotals& t = totals[w];
    t.plan = kPreviewPlans[w];
    for (std::size_t k = 1; k < passes.size(); ++k) {
      const Metrics& f = passes[k].preview_floors[w];
      t.cut_time_s += f.cut_time_s;
      t.oracle_cut_time_s += f.oracle_cut_time_s;
      for (const KnotEvent& e : f.knots) {
        t.knots.add(e);
      }
      t.remembered.add(remembered_knots(f, passes[k - 1].metrics));
    }
    t.throughput_ratio = t.cut_time_s > 0.0 ? t.oracle_cut_time_s / t.cut_time_s : 0.0;
  }
  return totals;
}

}  // namespace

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
  l.preview_floors = preview_floor_totals(passes);
  return l;
}

nlohmann::json knots_json(const KnotTotals& k) {
  return {{"count", k.count}, {"peak_a", k.peak_a}, {"overcurrent_a_s", k.overcurrent_a_s}};
}

nlohmann::json preview_floors_json(const std::vector<PreviewFloorTotals>& floors) {
  nlohmann::json j = nlohmann::json::array();
  for (const PreviewFloorTotals& f : floors) {
    j.push_back({{"window_cm", 100.0 * f.plan.window_m},
                 {"depth_share", f.plan.depth_share},
                 {"throughput_ratio", f.throughput_ratio},
                 {"knots", knots_json(f.knots)},
                 {"remembered_knots", knots_json(f.remembered)}});
  }
  return j;
}

nlohmann::json later_passes_json(const LaterPasses& l) {
  return {{"passes", l.passes},
          {"cut_time_s", l.cut_time_s},
          {"oracle_cut_time_s", l.oracle_cut_time_s},
          {"throughput_ratio", l.throughput_ratio},
          {"knots", knots_json(l.knots)},
          {"remembered_knots", knots_json(l.remembered)},
          {"floor_remembered_knots", knots_json(l.floor_remembered)},
          {"preview_floors", preview_floors_json(l.preview_floors)}};
}

}  // namespace bench

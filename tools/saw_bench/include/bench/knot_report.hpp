// The knots of a whole log's passes taken together (docs/bench.md, "Knots, and knots
// remembered"): from the second pass on, where a preview of the pass before could act,
// the knots the pass before had cut near, against the causal floor's at the same knots.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench/knot_metrics.hpp"
#include "bench/preview_floor.hpp"
#include "bench/run.hpp"

namespace bench {

// The knots of `pass` that the pass before cut near (knot_metrics.hpp, remembered).
KnotTotals remembered_knots(const Metrics& pass, const Metrics& before);

// The preview floor over the same passes with one plan (preview_floor.hpp).
struct PreviewFloorTotals {
  PreviewPlan plan{0.0, 0.0};
  double cut_time_s = 0.0;
  double oracle_cut_time_s = 0.0;
  double throughput_ratio = 0.0;
  KnotTotals knots;
  KnotTotals remembered;
};

struct LaterPasses {
  std::size_t passes = 0;  // from the second on
  double cut_time_s = 0.0;
  double oracle_cut_time_s = 0.0;
  double throughput_ratio = 0.0;
  KnotTotals knots;
  KnotTotals remembered;
  KnotTotals floor_remembered;                     // the causal floor's at the same knots
  std::vector<PreviewFloorTotals> preview_floors;  // where every pass has them
};

LaterPasses later_passes(const std::vector<RunResult>& passes);

nlohmann::json knots_json(const KnotTotals& k);
nlohmann::json preview_floors_json(const std::vector<PreviewFloorTotals>& floors);
nlohmann::json later_passes_json(const LaterPasses& l);

}  // namespace bench

#include "bench/knot_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "bench/metrics.hpp"

namespace bench {

std::vector<KnotEvent> knot_spans(const plant_sim::LogProfile& log) {
  constexpr double kStepM = 1e-3;
  std::vector<KnotEvent> out;
  const auto steps = static_cast<long>(std::ceil(log.length_m() / kStepM));
  for (long i = 0; i <= steps; ++i) {
    const double x = std::min(log.length_m(), static_cast<double>(i) * kStepM);
    const double excess = log.knot_excess(x);
    if (!(excess > kKnotExcess)) {
      continue;
    }
    if (out.empty() || x - out.back().to_m > kKnotMergeM) {
      out.push_back({x, x, excess});
    }
    out.back().to_m = x;
    out.back().excess = std::max(out.back().excess, excess);
  }
  return out;
}

namespace {

// When the blade first reaches x, from sample start on; the trace's end if never.
double arrival_s(const std::vector<Sample>& trace, std::size_t start, std::size_t last, double x_m,
                 std::size_t& cursor) {
  cursor = std::max(cursor, start);
  while (cursor <= last && trace[cursor].x_m < x_m) {
    ++cursor;
  }
  return cursor <= last ? trace[cursor].time_s : trace[last].time_s + 1.0;
}

}  // namespace

void judge_knots(const std::vector<Sample>& trace, std::size_t start, std::size_t last,
                 const RunLimits& limits, std::vector<KnotEvent>& knots) {
  if (trace.empty() || last >= trace.size() || start > last) {
    return;
  }
  const double tail_s = kKnotTailLags * limits.load_lag_s;
  std::size_t cursor = start;
  std::size_t i = start;
  for (KnotEvent& k : knots) {
    const double from_s = arrival_s(trace, start, last, k.from_m, cursor);
    std::size_t leave = cursor;
    const double until_s = arrival_s(trace, start, last, k.to_m, leave) + tail_s;
    k.reached = from_s <= trace[last].time_s;
    i = std::max(i, cursor);
    for (; i <= last && trace[i].time_s <= until_s; ++i) {
      const double over_a = trace[i].load_current_a - limits.current_limit_a;
      k.peak_a = std::max(k.peak_a, trace[i].load_current_a);
      if (i > start && over_a > 0.0) {
        k.overcurrent_a_s += over_a * (trace[i].time_s - trace[i - 1].time_s);
      }
    }
  }
}

bool remembered(const KnotEvent& k, const std::vector<KnotEvent>& before) {
  return std::any_of(before.begin(), before.end(), [&](const KnotEvent& b) {
    return b.from_m - kRememberedWithinM <= k.to_m && k.from_m <= b.to_m + kRememberedWithinM;
  });
}

void KnotTotals::add(const KnotEvent& k) {
  if (!k.reached) {
    return;
  }
  ++count;
  peak_a = std::max(peak_a, k.peak_a);
  overcurrent_a_s += k.overcurrent_a_s;
}

void KnotTotals::add(const KnotTotals& t) {
  count += t.count;
  peak_a = std::max(peak_a, t.peak_a);
  overcurrent_a_s += t.overcurrent_a_s;
}

}  // namespace bench

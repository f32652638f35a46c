#include "bench/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace bench {
namespace {

// Weighted RMS accumulator.
struct Rms {
  double sum = 0.0;
  double weight = 0.0;
  void add(double value, double w) {
    sum += value * value * w;
    weight += w;
  }
  double value() const { return weight > 0.0 ? std::sqrt(sum / weight) : 0.0; }
};

// The cut: from the first sample at or past the face to the first at or past the end.
// Either index is trace.size() when the trace never gets there.
struct CutSpan {
  std::size_t start;
  std::size_t end;
};

CutSpan find_cut(const std::vector<Sample>& trace, double length_m) {
  std::size_t start = trace.size();
  std::size_t end = trace.size();
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (start == trace.size() && trace[i].x_m >= 0.0) {
      start = i;
    }
    if (start != trace.size() && trace[i].x_m >= length_m) {
      end = i;
      break;
    }
  }
  return {start, end};
}

// The face and the end are crossed between two samples: interpolating gives the instant
// itself, not that of the sample after it.
double crossing_time_s(const std::vector<Sample>& trace, std::size_t i, double level_m) {
  if (i == 0 || trace[i].x_m == trace[i - 1].x_m) {
    return trace[i].time_s;
  }
  const double f = (level_m - trace[i - 1].x_m) / (trace[i].x_m - trace[i - 1].x_m);
  return trace[i - 1].time_s + f * (trace[i].time_s - trace[i - 1].time_s);
}

// The peak, the overcurrent integral and the RMS errors over samples start..last.
void add_tracking_metrics(const std::vector<Sample>& trace, std::size_t start, std::size_t last,
                          const RunLimits& limits, double wood_from_m, double length_m,
                          Metrics& m) {
  // Over x in [wood + entry + 0.2, length - 0.1], each sample weighted by the distance it
  // moved: from the wood where the plane meets it.
  const double from = wood_from_m + limits.entry_length_m + 0.2;
  const double to = length_m - 0.1;
  Rms current;
  Rms kj;
  for (std::size_t i = start; i <= last; ++i) {
    const Sample& s = trace[i];
    m.current_peak_a = std::max(m.current_peak_a, s.load_current_a);
    if (i > start) {
      const double dt = s.time_s - trace[i - 1].time_s;
      m.overcurrent_a_s += std::max(0.0, s.load_current_a - limits.current_limit_a) * dt;
      const double dx = s.x_m - trace[i - 1].x_m;
      if (dx > 0.0 && s.x_m >= from && s.x_m <= to) {
        current.add(s.load_current_a - limits.current_limit_a, dx);
        if (s.kj_true_a_per_rpm > 0.0) {
          kj.add(s.kj_estimate_a_per_rpm / s.kj_true_a_per_rpm - 1.0, dx);
        }
      }
    }
  }
  m.current_rms_error_a = current.value();
  m.kj_rms_rel_error = kj.value();
}

// The gullets' fill over samples start..last, from the true feed and the cut's height.
void add_gullet_metrics(const std::vector<Sample>& trace, std::size_t start, std::size_t last,
                        const plant_sim::LogProfile& log, const plant_sim::BladeSpec& blade,
                        Metrics& m) {
  for (std::size_t i = start; i <= last; ++i) {
    const Sample& s = trace[i];
    if (!log.in_wood(s.x_m)) {
      continue;
    }
    const double fill = blade.fill_of(s.feed_m_s, log.cut_height_cm(s.x_m));
    m.gullet_fill_peak = std::max(m.gullet_fill_peak, fill);
    if (i > start && fill > blade.fill) {
      m.gullet_over_m += std::max(0.0, s.x_m - trace[i - 1].x_m);
    }
  }
}

// How far past the end before the carriage first stands still.
double overtravel_m(const std::vector<Sample>& trace, std::size_t end, double length_m) {
  double furthest = length_m;
  for (std::size_t i = end; i < trace.size(); ++i) {
    furthest = std::max(furthest, trace[i].x_m);
    if (std::abs(trace[i].feed_m_s) < 1e-4) {
      break;
    }
  }
  return furthest - length_m;
}

}  // namespace

double oracle_speed_m_s(const plant_sim::LogProfile& log, const RunLimits& l, double x) {
  double v = l.max_feed_m_min / 60.0;
  // An opening cut's air before its wood, at the feed limit; the lead-in before a face
  // the plane cuts is the entry's.
  const double wood = log.wood_from_m();
  const bool air = wood > 0.0 && x < wood;
  if (!air && x < wood + l.entry_length_m) {
    v = l.entry_speed_m_min / 60.0;
  } else if (const double kj = log.kj_a_per_rpm(x); kj > 0.0) {
    v = std::min(v, kFeedPerRpmMS * l.oracle_limit_a() / kj);
  }
  const double height_cm = log.in_wood(x) ? log.cut_height_cm(x) : 0.0;
  return l.blade && height_cm > 0.0 ? std::min(v, l.blade->feed_limit_m_s(height_cm)) : v;
}

double oracle_cut_time_s(const plant_sim::LogProfile& log, const RunLimits& limits) {
  // 1/v steps at the entry length and the knot edges, so those are pieces of their own;
  // inside a piece it is smooth but for the kink where the feed limit takes over, and
  // the midpoint rule at 1 mm or finer is exact to well under a millisecond there.
  // It ends where the board is through: the exit end, or where the plane leaves the wood.
  const double end_m = log.wood_to_m();
  std::vector<double> edges = log.breakpoints_m();
  std::erase_if(edges, [&](double at) { return at > end_m; });
  for (const double at : {log.wood_from_m(), log.wood_from_m() + limits.entry_length_m, end_m}) {
    if (at > 0.0 && at <= end_m) {
      edges.push_back(at);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  constexpr double kStepM = 1e-3;
  double t = 0.0;
  for (std::size_t k = 1; k < edges.size(); ++k) {
    const double width = edges[k] - edges[k - 1];
    if (width <= 0.0) {
      continue;
    }
    const auto steps = static_cast<long>(std::ceil(width / kStepM));
    const double dx = width / static_cast<double>(steps);
    for (long i = 0; i < steps; ++i) {
      t += dx / oracle_speed_m_s(log, limits, edges[k - 1] + (static_cast<double>(i) + 0.5) * dx);
    }
  }
  return t;
}

Metrics compute_metrics(const std::vector<Sample>& trace, const plant_sim::LogProfile& log,
                        const RunLimits& limits) {
  Metrics m;
  m.oracle_cut_time_s = oracle_cut_time_s(log, limits);
  // The cut ends where the board is through: the tail, or the air a plane leaves the wood
  // for before it.
  const double length = log.wood_to_m();
  const CutSpan cut = find_cut(trace, length);
  if (cut.start == trace.size()) {
    return m;
  }
  m.cut_complete = cut.end != trace.size();
  const std::size_t last = m.cut_complete ? cut.end : trace.size() - 1;
  const double t0 = crossing_time_s(trace, cut.start, 0.0);
  if (m.cut_complete) {
    m.cut_time_s = crossing_time_s(trace, cut.end, length) - t0;
    m.throughput_ratio = m.oracle_cut_time_s / m.cut_time_s;
    m.mean_feed_m_min = length / m.cut_time_s * 60.0;
  }
  add_tracking_metrics(trace, cut.start, last, limits, log.wood_from_m(), length, m);
  if (limits.blade) {
    add_gullet_metrics(trace, cut.start, last, log, *limits.blade, m);
  }
  m.knots = knot_spans(log);
  judge_knots(trace, cut.start, last, limits, m.knots);
  for (const KnotEvent& k : m.knots) {
    m.knot_totals.add(k);
  }
  if (m.cut_complete) {
    m.overtravel_m = overtravel_m(trace, cut.end, length);
  }
  return m;
}

}  // namespace bench

#include "bench/passes.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/knot_report.hpp"
#include "bench/outputs.hpp"
#include "plant_sim/log_profile.hpp"
#include "plant_sim/stem.hpp"

namespace bench {

namespace {

// The passes' metrics taken together: times, overcurrents, the distances over the
// gullet limit and the knots' totals summed, the highest peak, gullet fill and
// overtravel, the rest weighted by cut time.
Metrics merged_metrics(const std::vector<const Metrics*>& passes) {
  Metrics m;
  m.cut_complete = !passes.empty();
  double rms_sq = 0.0;
  double kj_sq = 0.0;
  double feed = 0.0;
  for (const Metrics* p : passes) {
    m.cut_complete = m.cut_complete && p->cut_complete;
    m.cut_time_s += p->cut_time_s;
    m.oracle_cut_time_s += p->oracle_cut_time_s;
    m.overcurrent_a_s += p->overcurrent_a_s;
    m.current_peak_a = std::max(m.current_peak_a, p->current_peak_a);
    m.overtravel_m = std::max(m.overtravel_m, p->overtravel_m);
    m.gullet_fill_peak = std::max(m.gullet_fill_peak, p->gullet_fill_peak);
    m.gullet_over_m += p->gullet_over_m;
    m.knot_totals.add(p->knot_totals);
    rms_sq += p->current_rms_error_a * p->current_rms_error_a * p->cut_time_s;
    kj_sq += p->kj_rms_rel_error * p->kj_rms_rel_error * p->cut_time_s;
    feed += p->mean_feed_m_min * p->cut_time_s;
  }
  if (m.cut_time_s > 0.0) {
    m.throughput_ratio = m.oracle_cut_time_s / m.cut_time_s;
    m.current_rms_error_a = std::sqrt(rms_sq / m.cut_time_s);
    m.kj_rms_rel_error = std::sqrt(kj_sq / m.cut_time_s);
    m.mean_feed_m_min = feed / m.cut_time_s;
  }
  return m;
}

std::vector<const Metrics*> pass_metrics(const std::vector<RunResult>& passes, bool floor) {
  std::vector<const Metrics*> out;
  for (const RunResult& r : passes) {
    out.push_back(floor ? &r.floor : &r.metrics);
  }
  return out;
}

}  // namespace

Breakdown breakdown(const std::vector<RunResult>& passes, const plant_sim::Scenario& s) {
  Breakdown b;
  b.passes_planned = plant_sim::LogProfile::passes(s.log);
  b.passes_cut = passes.size();
  b.completed = passes.size() == b.passes_planned;
  for (const RunResult& r : passes) {
    b.completed = b.completed && completed_without_stop(r) && r.metrics.cut_complete;
    for (const std::string& f : r.faults) {
      if (std::find(b.faults.begin(), b.faults.end(), f) == b.faults.end()) {
        b.faults.push_back(f);
      }
    }
  }
  const Metrics m = merged_metrics(pass_metrics(passes, false));
  const Metrics floor = merged_metrics(pass_metrics(passes, true));
  b.cut_time_s = m.cut_time_s;
  b.oracle_cut_time_s = m.oracle_cut_time_s;
  b.throughput_ratio = m.throughput_ratio;
  b.overcurrent_a_s = m.overcurrent_a_s;
  b.current_peak_a = m.current_peak_a;
  b.gullet_fill_peak = m.gullet_fill_peak;
  b.gullet_over_m = m.gullet_over_m;
  b.floor_cut_time_s = floor.cut_time_s;
  b.floor_overcurrent_a_s = floor.overcurrent_a_s;
  b.floor_peak_a = floor.current_peak_a;
  b.floor_throughput_ratio =
      b.floor_cut_time_s > 0.0 ? b.oracle_cut_time_s / b.floor_cut_time_s : 0.0;
  return b;
}

RunResult merged_run(const std::vector<RunResult>& passes, const plant_sim::Scenario& s) {
  RunResult r = passes.front();
  r.trace.clear();
  r.link_log.clear();
  r.late_floors.clear();
  r.operator_floors.clear();
  r.preview_floors.clear();
  const Breakdown b = breakdown(passes, s);
  r.sim_time_s = 0.0;
  r.wall_time_s = 0.0;
  for (const RunResult& p : passes) {
    r.error = r.error.empty() ? p.error : r.error;
    r.stopping_fault = r.stopping_fault || p.stopping_fault;
    r.floor_computed = r.floor_computed && p.floor_computed;
    r.sim_time_s += p.sim_time_s;
    r.wall_time_s += p.wall_time_s;
  }
  r.metrics = merged_metrics(pass_metrics(passes, false));
  r.floor = merged_metrics(pass_metrics(passes, true));
  r.metrics.cut_complete = r.metrics.cut_complete && b.passes_cut == b.passes_planned;
  r.returned = b.completed;
  r.faults = b.faults;
  return r;
}

std::string breakdown_verdict(const std::vector<RunResult>& passes, const plant_sim::Scenario& s) {
  for (std::size_t k = 0; k < passes.size(); ++k) {
    if (const std::string why = verdict(passes[k], s); !why.empty()) {
      return "pass " + std::to_string(k + 1) + ": " + why;
    }
  }
  const std::size_t planned = plant_sim::LogProfile::passes(s.log);
  if (passes.size() < planned) {
    return "only " + std::to_string(passes.size()) + " of " + std::to_string(planned) +
           " passes were cut";
  }
  return {};
}

void add_whole_log_keys(const plant_sim::LogSpec& log, nlohmann::json& log_json) {
  if (log.ovality != 1.0) {
    log_json["ovality"] = log.ovality;
  }
  if (!log.radial_hardness.empty()) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : log.radial_hardness) {
      points.push_back({p.at_share, p.factor});
    }
    log_json["radial_hardness"] = points;
  }
  if (!log.whorls.empty()) {
    nlohmann::json whorls = nlohmann::json::array();
    for (const auto& w : log.whorls) {
      nlohmann::json branches = nlohmann::json::array();
      for (const auto& b : w.branches) {
        branches.push_back({{"azimuth_deg", b.azimuth_deg},
                            {"rise_deg", b.rise_deg},
                            {"diameter_cm", b.diameter_cm},
                            {"hardness", b.hardness}});
      }
      whorls.push_back({{"at_m", w.at_m}, {"branches", branches}});
    }
    log_json["whorls"] = whorls;
  }
  if (log.setworks) {
    log_json["setworks"] = {{"first_offset_cm", log.setworks->first_offset_cm},
                            {"boards_cm", log.setworks->boards_cm},
                            {"kerf_cm", log.setworks->kerf_cm}};
  }
}

nlohmann::json breakdown_json(const std::vector<RunResult>& passes, const plant_sim::Scenario& s,
                              Controller c, const std::string& target) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["controller"] = name(c);
  j["target"] = target;
  j["passes"] = nlohmann::json::array();
  const std::vector<double> offsets_cm = plant_sim::pass_offsets_cm(s.log);
  for (std::size_t k = 0; k < passes.size(); ++k) {
    nlohmann::json p = summary_json(passes[k], s, c, target);
    p["pass"] = k + 1;
    p["offset_cm"] = offsets_cm[std::min(k, offsets_cm.size() - 1)];
    if (k > 0) {
      p["remembered_knots"] =
          knots_json(remembered_knots(passes[k].metrics, passes[k - 1].metrics));
    }
    j["passes"].push_back(p);
  }
  const Breakdown b = breakdown(passes, s);
  j["log"] = {{"passes_planned", b.passes_planned},
              {"passes_cut", b.passes_cut},
              {"completed", b.completed},
              {"cut_time_s", b.cut_time_s},
              {"oracle_cut_time_s", b.oracle_cut_time_s},
              {"throughput_ratio", b.throughput_ratio},
              {"overcurrent_a_s", b.overcurrent_a_s},
              {"current_peak_a", b.current_peak_a},
              {"floor_throughput_ratio", b.floor_throughput_ratio},
              {"floor_overcurrent_a_s", b.floor_overcurrent_a_s},
              {"floor_peak_a", b.floor_peak_a},
              {"faults", b.faults}};
  if (s.saw.blade) {
    j["log"]["gullet_fill_peak"] = b.gullet_fill_peak;
    j["log"]["gullet_fill_limit"] = s.saw.blade->fill;
    j["log"]["gullet_over_m"] = b.gullet_over_m;
  }
  if (passes.size() > 1) {
    j["log"]["from_pass_2"] = later_passes_json(later_passes(passes));
  }
  const std::string why = breakdown_verdict(passes, s);
  j["passed"] = why.empty();
  if (!why.empty()) {
    j["failure"] = why;
  }
  return j;
}

std::string write_breakdown_outputs(const std::vector<RunResult>& passes,
                                    const plant_sim::Scenario& s, Controller c,
                                    const std::string& target, const std::string& dir, bool plot) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return dir + ": " + ec.message();
  }
  for (std::size_t k = 0; k < passes.size(); ++k) {
    RunResult pass = passes[k];
    pass.link_log.clear();  // the session's, once, at the top (not in each pass's)
    const std::string written =
        write_run_outputs(pass, s, c, target, dir + "/pass-" + std::to_string(k + 1), plot);
    if (!written.empty()) {
      return written;
    }
    std::filesystem::remove(dir + "/pass-" + std::to_string(k + 1) + "/link.log", ec);
  }
  {
    std::ofstream out(dir + "/summary.json");
    out << breakdown_json(passes, s, c, target).dump(2) << '\n';
    if (!out) {
      return dir + "/summary.json: cannot be written";
    }
  }
  std::ofstream out(dir + "/link.log");
  if (!passes.empty()) {
    write_link_log(passes.back().link_log, out);
  }
  return out ? std::string{} : dir + "/link.log: cannot be written";
}

}  // namespace bench

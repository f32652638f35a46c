#include "bench/passes.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "bench/outputs.hpp"
#include "plant_sim/log_profile.hpp"

namespace bench {

Breakdown breakdown(const std::vector<RunResult>& passes, const plant_sim::Scenario& s) {
  Breakdown b;
  b.passes_planned = plant_sim::LogProfile::passes(s.log);
  b.passes_cut = passes.size();
  b.completed = passes.size() == b.passes_planned;
  for (const RunResult& r : passes) {
    b.completed = b.completed && completed_without_stop(r) && r.metrics.cut_complete;
    b.cut_time_s += r.metrics.cut_time_s;
    b.oracle_cut_time_s += r.metrics.oracle_cut_time_s;
    b.overcurrent_a_s += r.metrics.overcurrent_a_s;
    b.current_peak_a = std::max(b.current_peak_a, r.metrics.current_peak_a);
    b.floor_cut_time_s += r.floor.cut_time_s;
    b.floor_overcurrent_a_s += r.floor.overcurrent_a_s;
    b.floor_peak_a = std::max(b.floor_peak_a, r.floor.current_peak_a);
    for (const std::string& f : r.faults) {
      if (std::find(b.faults.begin(), b.faults.end(), f) == b.faults.end()) {
        b.faults.push_back(f);
      }
    }
  }
  b.throughput_ratio = b.cut_time_s > 0.0 ? b.oracle_cut_time_s / b.cut_time_s : 0.0;
  b.floor_throughput_ratio =
      b.floor_cut_time_s > 0.0 ? b.oracle_cut_time_s / b.floor_cut_time_s : 0.0;
  return b;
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

nlohmann::json breakdown_json(const std::vector<RunResult>& passes, const plant_sim::Scenario& s,
                              Controller c, const std::string& target) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["controller"] = name(c);
  j["target"] = target;
  j["passes"] = nlohmann::json::array();
  for (std::size_t k = 0; k < passes.size(); ++k) {
    nlohmann::json p = summary_json(passes[k], s, c, target);
    p["pass"] = k + 1;
    p["offset_cm"] =
        plant_sim::LogProfile(s.log, s.saw.load_coefficient_a_per_rpm_cm, k).offset_cm();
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

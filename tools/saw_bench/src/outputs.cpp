#include "bench/outputs.hpp"

#include "bench/passes.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "bench/causal_floor.hpp"
#include "bench/knot_report.hpp"
#include "firmware/faults.hpp"

namespace bench {
namespace {

bool is_fault_name(const std::string& n) {
  for (int f = 0; f < firmware::kFaultCount; ++f) {
    if (n == firmware::kFaults[f].name) {
      return true;
    }
  }
  return false;
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

bool is_stopping(const std::string& fault) {
  for (int f = 0; f < firmware::kFaultCount; ++f) {
    if (fault == firmware::kFaults[f].name) {
      return firmware::kFaults[f].reaction != firmware::Reaction::warn;
    }
  }
  return true;  // a name the firmware does not list is never benign
}

// gnuplot single-quoted string: a quote is doubled.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) {
    out += ch;
    if (ch == '\'') {
      out += '\'';
    }
  }
  return out + "'";
}

// POSIX shell single-quoted string: a quote closes, is escaped, and reopens.
std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) {
    out += (ch == '\'') ? std::string("'\\''") : std::string(1, ch);
  }
  return out + "'";
}

}  // namespace

std::string unknown_fault_names(const plant_sim::Scenario& s) {
  std::string out;
  for (const auto& n : s.expected_faults) {
    if (!is_fault_name(n)) {
      out += (out.empty() ? "" : ", ") + n;
    }
  }
  return out;
}

std::string verdict(const RunResult& r, const plant_sim::Scenario& s) {
  if (!r.error.empty()) {
    return r.error;
  }
  for (const auto& f : r.faults) {
    if (is_stopping(f) && !contains(s.expected_faults, f)) {
      return "fault " + f + ", which the scenario does not provoke";
    }
  }
  for (const auto& f : s.expected_faults) {
    if (!contains(r.faults, f)) {
      return "expected fault " + f + " did not happen";
    }
  }
  if (s.expected_faults.empty()) {
    if (!r.metrics.cut_complete) {
      return "the cut did not reach the end of the log";
    }
    if (!r.returned) {
      return "the carriage did not return to the entry point";
    }
  }
  return {};
}

namespace {

nlohmann::json search_json(const ConstantFeedSearch& f) {
  return {{"trials", f.trials},           {"found", f.found},
          {"guess_m_min", f.guess_m_min}, {"low_m_min", f.low_m_min},
          {"high_m_min", f.high_m_min},   {"sim_time_s", f.sim_time_s},
          {"wall_time_s", f.wall_time_s}};
}

nlohmann::json costs_json(const LoopCosts& k) {
  return {{"icount_shift", k.icount_shift},
          {"speed_tick",
           {{"ticks", k.speed_ticks},
            {"mean", k.speed_mean},
            {"worst", k.speed_worst},
            {"worst_at_s", k.speed_worst_at_s},
            {"worst_state", k.speed_worst_state}}},
          {"load_tick",
           {{"ticks", k.load_ticks},
            {"mean", k.load_mean},
            {"worst", k.load_worst},
            {"worst_at_s", k.load_worst_at_s},
            {"worst_state", k.load_worst_state}}}};
}

// What the firmware identified, beside the plant's truth.
nlohmann::json identified_json(const RunResult& r) {
  return {{"no_load_current_a", r.identified_no_load_current_a},
          {"true_no_load_current_a", r.true_no_load_current_a},
          {"load_lag_s", r.identified_load_lag_s},
          {"true_load_lag_s", r.true_load_lag_s},
          {"true_entry_lag_s", r.true_entry_lag_s},
          {"speed_lag_s", r.identified_speed_lag_s},
          {"true_speed_lag_s", r.true_speed_lag_s},
          {"entry_batch_kj_a_per_rpm", r.entry_batch_kj_a_per_rpm},
          {"entry_true_kj_a_per_rpm", r.entry_true_kj_a_per_rpm}};
}

// The causal floor and its later detections (bench.md).
void add_floors(const RunResult& r, nlohmann::json& j) {
  j["floor_throughput_ratio"] = r.floor.throughput_ratio;
  j["floor_peak_a"] = r.floor.current_peak_a;
  j["floor_overcurrent_a_s"] = r.floor.overcurrent_a_s;
  j["floor_rms_error_a"] = r.floor.current_rms_error_a;
  nlohmann::json late = nlohmann::json::array();
  for (std::size_t i = 0; i < r.late_floors.size(); ++i) {
    const Metrics& f = r.late_floors[i];
    nlohmann::json entry = {{"detection_delay_s", kLateFloorDelaysS[i]},
                            {"rms_error_a", f.current_rms_error_a},
                            {"peak_a", f.current_peak_a},
                            {"overcurrent_a_s", f.overcurrent_a_s},
                            {"throughput_ratio", f.throughput_ratio}};
    if (i < r.operator_floors.size()) {
      entry["operator_acceleration_rms_error_a"] = r.operator_floors[i].current_rms_error_a;
    }
    late.push_back(entry);
  }
  j["floor_late"] = late;
  j["floor_operator_acceleration_m_s2"] = r.operator_acceleration_m_s2;
}

nlohmann::json saw_json(const plant_sim::SawSpec& saw) {
  nlohmann::json j = {
      {"current_limit_a", saw.current_limit_a},
      {"no_load_current_a", saw.no_load_current_a},
      {"load_coefficient_a_per_rpm_cm", saw.load_coefficient_a_per_rpm_cm},
      {"load_time_constant_s", saw.load_time_constant_s},
      {"model", saw.model == plant_sim::SawModel::induction ? "induction" : "first-order"},
      {"rated_current_a", saw.rated_current_a},
      {"rated_output_w", saw.rated_output_w},
      {"rated_speed_rpm", saw.rated_speed_rpm},
      {"line_voltage_v", saw.line_voltage_v},
      {"ripple_fraction", saw.ripple_fraction}};
  if (saw.cutting_w_per_a > 0.0) {
    j["cutting_w_per_a"] = saw.cutting_w_per_a;
  }
  if (saw.blade) {
    j["blade"] = {{"pitch_mm", saw.blade->pitch_mm},
                  {"gullet_area_mm2", saw.blade->gullet_area_mm2},
                  {"speed_m_s", saw.blade->speed_m_s},
                  {"fill", saw.blade->fill}};
  }
  return j;
}

}  // namespace

nlohmann::json summary_json(const RunResult& r, const plant_sim::Scenario& s, Controller c,
                            const std::string& target) {
  const Metrics& m = r.metrics;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["controller"] = name(c);
  j["target"] = target;
  j["entry_speed_m_min"] = r.limits.entry_speed_m_min;
  j["entry_length_m"] = r.limits.entry_length_m;
  j["max_feed_m_min"] = r.limits.max_feed_m_min;
  j["current_limit_a"] = r.limits.current_limit_a;
  if (c == Controller::constant_feed) {
    j["constant_feed_m_min"] = r.constant_feed_m_min;
    j["constant_feed_search"] = search_json(r.search);
  }
  j["cut_complete"] = m.cut_complete;
  j["returned"] = r.returned;
  j["cut_time_s"] = m.cut_time_s;
  j["oracle_cut_time_s"] = m.oracle_cut_time_s;
  j["throughput_ratio"] = m.throughput_ratio;
  j["current_rms_error_a"] = m.current_rms_error_a;
  j["current_peak_a"] = m.current_peak_a;
  j["overcurrent_a_s"] = m.overcurrent_a_s;
  j["kj_rms_rel_error"] = m.kj_rms_rel_error;
  j["mean_feed_m_min"] = m.mean_feed_m_min;
  j["overtravel_m"] = m.overtravel_m;
  j["cut_limit_a"] = r.limits.oracle_limit_a();
  if (r.limits.blade) {
    j["gullet_fill_peak"] = m.gullet_fill_peak;
    j["gullet_fill_limit"] = r.limits.blade->fill;
    j["gullet_over_m"] = m.gullet_over_m;
  }
  j["knots"] = knots_json(m.knot_totals);
  if (r.floor_computed) {
    add_floors(r, j);
    j["floor_knots"] = knots_json(r.floor.knot_totals);
  }
  j["identified"] = identified_json(r);
  j["faults"] = r.faults;
  j["expected_faults"] = s.expected_faults;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["speed_x"] = r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0;
  if (r.costs.measured) {
    j["instructions"] = costs_json(r.costs);
  }
  const std::string why = verdict(r, s);
  j["passed"] = why.empty();
  if (!why.empty()) {
    j["failure"] = why;
  }
  return j;
}

nlohmann::json scenario_json(const plant_sim::Scenario& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["log"] = {{"length_m", s.log.length_m},
              {"entry_diameter_cm", s.log.entry_diameter_cm},
              {"exit_diameter_cm", s.log.exit_diameter_cm},
              {"hardness", s.log.hardness}};
  if (!s.log.hardness_profile.empty()) {
    nlohmann::json profile = nlohmann::json::array();
    for (const auto& p : s.log.hardness_profile) {
      profile.push_back({p.at_m, p.factor});
    }
    j["log"]["hardness_profile"] = profile;
  }
  j["log"]["knots"] = nlohmann::json::array();
  for (const auto& k : s.log.knots) {
    j["log"]["knots"].push_back(
        {{"at_m", k.at_m}, {"length_m", k.length_m}, {"hardness", k.hardness}});
  }
  add_whole_log_keys(s.log, j["log"]);
  j["saw"] = saw_json(s.saw);
  const plant_sim::SensorSpec& e = s.sensors;
  j["sensors"] = {
      {"current_noise_a", e.current_noise_a},
      {"seed", e.seed},
      {"current_transducer",
       e.current_transducer == plant_sim::CurrentTransducer::true_rms ? "true-rms" : "ideal"},
      {"current_t90_s", e.current_t90_s},
      {"current_gain_error", e.current_gain_error},
      {"current_offset_a", e.current_offset_a},
      {"tach_gain_error", e.tach_gain_error},
      {"tach_noise_rpm", e.tach_noise_rpm}};
  if (s.machine.carriage_mass_kg || s.machine.rolling_resistance) {
    j["machine"] = nlohmann::json::object();
    if (s.machine.carriage_mass_kg) {
      j["machine"]["carriage_mass_kg"] = *s.machine.carriage_mass_kg;
    }
    if (s.machine.rolling_resistance) {
      j["machine"]["rolling_resistance"] = *s.machine.rolling_resistance;
    }
  }
  if (!s.expected_faults.empty()) {
    j["expected_faults"] = s.expected_faults;
  }
  return j;
}

void write_trace_csv(const RunResult& r, std::ostream& out) {
  out << "time_s,state,position_m,feed_m_min,load_current_a,setpoint_a,kj_estimate_a_per_rpm,"
         "p0,p1,p2,faults_hex,true_x_m,true_feed_m_min,true_load_current_a,true_kj_a_per_rpm,"
         "oracle_feed_m_min\n";
  for (const TraceRow& t : r.trace) {
    std::ostringstream faults;
    faults << std::hex << t.faults;
    out << t.time_s << ',' << t.state << ',' << t.position_m << ',' << t.feed_m_min << ','
        << t.load_current_a << ',' << t.setpoint_a << ',' << t.kj_estimate_a_per_rpm << ',' << t.p0
        << ',' << t.p1 << ',' << t.p2 << ',' << faults.str() << ',' << t.true_x_m << ','
        << t.true_feed_m_min << ',' << t.true_load_current_a << ',' << t.true_kj_a_per_rpm << ','
        << t.oracle_feed_m_min << '\n';
  }
}

void write_link_log(const std::vector<rig::LinkLine>& lines, std::ostream& out) {
  for (const rig::LinkLine& l : lines) {
    out << std::setw(7) << l.time_ms << (l.sent ? " > " : " < ") << l.text << '\n';
  }
}

std::string plot_script(const plant_sim::Scenario& s, Controller c, const RunLimits& limits,
                        const std::string& dir) {
  const double length = s.log.length_m;
  std::ostringstream g;
  g.precision(6);
  g << "# Draws trace.png from trace.csv: saw-bench writes it, gnuplot runs it.\n"
    << "set datafile separator ','\n"
    << "set terminal pngcairo size 1100,1000 font 'Sans,10'\n"
    << "set output " << quoted(dir + "/trace.png") << "\n"
    << "data = " << quoted(dir + "/trace.csv") << "\n"
    << "set multiplot layout 3,1 title " << quoted(s.name + ": " + name(c)) << "\n"
    << "set xrange [-0.1:" << length + 0.15 << "]\n"
    << "set grid\n"
    << "set key at graph 0.995, graph 0.97 right top box opaque\n"
    << "set lmargin 10\n"
    << "# in the wood: the rows from entry to the tail stop\n"
    << "cutting(x) = (strcol(2) eq 'entry' || strcol(2) eq 'cut' || strcol(2) eq 'tail_stop') "
       "? x : NaN\n";
  // The entry phase and the knots, shaded in every panel.
  int id = 1;
  g << "set object " << id++ << " rect from 0, graph 0 to " << limits.entry_length_m
    << ", graph 1 fc rgb '#d8e4f0' fs solid 0.6 noborder behind\n";
  g << "set label " << id << " 'entry' at " << limits.entry_length_m / 2.0
    << ", graph 0.06 center\n";
  for (const auto& k : s.log.knots) {
    g << "set object " << ++id << " rect from " << k.at_m << ", graph 0 to " << k.at_m + k.length_m
      << ", graph 1 fc rgb '#f3c9a0' fs solid 0.8 noborder behind\n";
    g << "set label " << id << " sprintf('knot x%.1f', " << k.hardness << ") at "
      << k.at_m + k.length_m << ", graph 0.93 offset 0.5,0\n";
  }
  g << "set ylabel 'saw load current I_A [A]'\n"
    << "set format x ''\n"
    << "plot data skip 1 using 12:(cutting($14)) with lines lw 1.5 lc rgb '#1f4e9a' title "
       "'I_A (true)', \\\n"
    << "     data skip 1 using 12:(cutting($5)) with lines lw 1 lc rgb '#7fa7d9' title "
       "'I_A (measured, 40 ms mean)', \\\n"
    << "     data skip 1 using 12:(cutting($6)) with lines lw 1.5 dt 2 lc rgb '#c0392b' title "
       "'setpoint'\n"
    << "set ylabel 'feed [m/min]'\n"
    << "plot data skip 1 using 12:(cutting($16)) with lines lw 1 dt 2 lc rgb '#888888' title "
       "'physical limit (oracle)', \\\n"
    << "     data skip 1 using 12:(cutting($13)) with lines lw 1.5 lc rgb '#27804a' title "
       "'feed'\n"
    << "set ylabel 'K_j [A/rpm]'\n"
    << "set xlabel 'position along the log x [m]'\n"
    << "set format x '%g'\n"
    << "plot data skip 1 using 12:(cutting($15)) with lines lw 1.5 lc rgb '#444444' title "
       "'K_j (true)', \\\n"
    << "     data skip 1 using 12:(cutting($7)) with lines lw 1.5 lc rgb '#d35400' title "
       "'K_j (estimate)'\n"
    << "unset multiplot\n";
  return g.str();
}

namespace {

// trace.gp, and trace.png drawn from it by gnuplot; what failed, or empty.
std::string draw_plot(const RunResult& r, const plant_sim::Scenario& s, Controller c,
                      const std::string& dir) {
  const std::string script = dir + "/trace.gp";
  {
    std::ofstream out(script);
    out << plot_script(s, c, r.limits, dir);
    if (!out) {
      return script + ": cannot be written";
    }
  }
  const std::string log = dir + "/gnuplot.log";
  const std::string command = "gnuplot " + shell_quoted(script) + " 2>" + shell_quoted(log);
  // NOLINTNEXTLINE(cert-env33-c): gnuplot is the plotting tool; the path is quoted.
  if (std::system(command.c_str()) != 0) {
    return "gnuplot failed (" + log + "); run with --no-plot to skip the plot";
  }
  std::error_code ec;
  if (std::filesystem::file_size(log, ec) == 0) {
    std::filesystem::remove(log, ec);
  }
  return {};
}

}  // namespace

std::string write_run_outputs(const RunResult& r, const plant_sim::Scenario& s, Controller c,
                              const std::string& target, const std::string& dir, bool plot) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return dir + ": " + ec.message();
  }
  {
    std::ofstream out(dir + "/summary.json");
    out << summary_json(r, s, c, target).dump(2) << '\n';
    if (!out) {
      return dir + "/summary.json: cannot be written";
    }
  }
  {
    std::ofstream out(dir + "/trace.csv");
    write_trace_csv(r, out);
    if (!out) {
      return dir + "/trace.csv: cannot be written";
    }
  }
  {
    std::ofstream out(dir + "/link.log");
    write_link_log(r.link_log, out);
    if (!out) {
      return dir + "/link.log: cannot be written";
    }
  }
  if (r.costs.measured) {
    // One row per 5 ms tick: what each interrupt cost, in instructions.
    std::ofstream out(dir + "/costs.csv");
    out << "tick,time_s,state,speed_tick_instructions,load_tick_instructions\n";
    std::size_t load = 0;
    for (const TickCost& t : r.tick_costs.speed_tick) {
      out << t.tick << ',' << 0.005 * t.tick << ',' << firmware::name(t.state) << ','
          << instructions_from_systick(t.systick_counts, r.costs.icount_shift) << ',';
      if (load < r.tick_costs.load_tick.size() && r.tick_costs.load_tick[load].tick == t.tick) {
        out << instructions_from_systick(r.tick_costs.load_tick[load].systick_counts,
                                         r.costs.icount_shift);
        ++load;
      }
      out << '\n';
    }
    if (!out) {
      return dir + "/costs.csv: cannot be written";
    }
  }
  // A run that never started has nothing to draw: its failure is the whole story.
  return plot && !r.trace.empty() ? draw_plot(r, s, c, dir) : std::string();
}

}  // namespace bench

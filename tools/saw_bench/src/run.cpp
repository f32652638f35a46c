#include "bench/run.hpp"

#include "run_once.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <sstream>

#include "bench/causal_floor.hpp"
#include "bench/constant_feed.hpp"
#include "bench/mill_link.hpp"
#include "bench/preview_floor.hpp"
#include "bench/qemu_saw.hpp"
#include "bench/speed_lag_truth.hpp"
#include "bench/true_gain.hpp"
#include "firmware/faults.hpp"
#include "rig/simulated_saw.hpp"

namespace bench {
namespace {

// "OK name=value unit" -> value.
std::optional<double> get_parameter(rig::VirtualSaw& saw, const std::string& name) {
  const std::string reply = saw.command("GET " + name);
  const auto eq = reply.find('=');
  if (reply.rfind("OK ", 0) != 0 || eq == std::string::npos) {
    return std::nullopt;
  }
  return std::stod(reply.substr(eq + 1));
}

// "T time_ms state position feed I setpoint K_j p0 p1 p2 faults_hex" (docs/protocol.md).
// from_chars, not a stream: this runs 25 times a simulated second.
bool parse_telemetry(const std::string& line, TraceRow& row) {
  const char* p = line.data();
  const char* const end = p + line.size();
  const auto word = [&]() -> std::string_view {
    while (p < end && *p == ' ') {
      ++p;
    }
    const char* const start = p;
    while (p < end && *p != ' ') {
      ++p;
    }
    return {start, static_cast<std::size_t>(p - start)};
  };
  const auto number = [&](double& out) {
    const std::string_view w = word();
    return !w.empty() &&
           std::from_chars(w.data(), w.data() + w.size(), out).ptr == w.data() + w.size();
  };
  double time_ms = 0.0;
  if (word() != "T" || !number(time_ms)) {
    return false;
  }
  row.state = std::string(word());
  if (!number(row.position_m) || !number(row.feed_m_min) || !number(row.load_current_a) ||
      !number(row.setpoint_a) || !number(row.kj_estimate_a_per_rpm) || !number(row.p0) ||
      !number(row.p1) || !number(row.p2)) {
    return false;
  }
  const std::string_view hex = word();
  if (hex.empty() || std::from_chars(hex.data(), hex.data() + hex.size(), row.faults, 16).ptr !=
                         hex.data() + hex.size()) {
    return false;
  }
  // The no-load current and the measure came later in the protocol: absent, they are 0.
  row.no_load_current_a = 0.0;
  row.measure = 0;
  double measure = 0.0;
  if (p < end && number(row.no_load_current_a) && number(measure)) {
    row.measure = static_cast<int>(measure);
  }
  // And the identified lags later still.
  row.load_lag_s = 0.0;
  row.speed_lag_s = 0.0;
  if (p < end && !(number(row.load_lag_s) && number(row.speed_lag_s))) {
    return false;
  }
  row.time_s = time_ms / 1000.0;
  return true;
}

// The settings that make each controller, over the link as an operator would type them.
std::vector<std::string> controller_setup(Controller c, const plant_sim::Scenario& s,
                                          double constant_feed) {
  switch (c) {
    case Controller::self_tuning:
      return {};
    case Controller::fixed_pid:
      // K_j frozen at a mid-range log's: 30 cm, hardness 1, on this saw. Its back-off's
      // prediction on the present speed: the fixed loop's best (docs/bench.md). It keeps
      // the braking feed-forward, which with the knot watch on half cycles is better for
      // it on every figure of the population.
      return {"SET fixed_kj_a_per_rpm " + link_number(s.saw.load_coefficient_a_per_rpm_cm * 30.0),
              "SET backoff_speed_delay 0"};
    case Controller::constant_feed:
      // A sawyer sets a fixed feed by the ammeter's red line: no more than 0.2 s over the
      // overload level. Under the firmware's own 4 s the search runs the motor at 1.6
      // times its rating through whole logs (docs/bench.md, "The constant feed").
      return {"SET monitor_feed_m_min " + link_number(constant_feed),
              "SET overcurrent_time_s " + link_number(detail::kConstantFeedOverloadS),
              "MONITOR ON"};
    case Controller::paper_literal:
      // Let the erratum's small K_j through instead of clamping it at kj_min.
      return {"SET kj_min_a_per_rpm 0.0005", "SET paper_literal_model 1"};
  }
  return {};
}

}  // namespace

std::optional<Controller> parse_controller(std::string_view n) {
  for (Controller c : kControllers) {
    if (n == name(c)) {
      return c;
    }
  }
  return std::nullopt;
}

const char* name(Controller c) {
  switch (c) {
    case Controller::self_tuning:
      return "self-tuning";
    case Controller::fixed_pid:
      return "fixed-pid";
    case Controller::constant_feed:
      return "constant-feed";
    case Controller::paper_literal:
      return "paper-literal";
  }
  return "?";
}

LoopCosts summarise_costs(const TickCosts& costs, int icount_shift) {
  LoopCosts c;
  c.icount_shift = icount_shift;
  const auto summarise = [&](const std::vector<TickCost>& ticks, double& mean, double& worst,
                             double& worst_at_s, std::string& worst_state) {
    double sum = 0.0;
    for (const TickCost& t : ticks) {
      const double instructions = instructions_from_systick(t.systick_counts, icount_shift);
      sum += instructions;
      if (instructions > worst) {
        worst = instructions;
        worst_at_s = 0.005 * t.tick;
        worst_state = firmware::name(t.state);
      }
    }
    mean = ticks.empty() ? 0.0 : sum / static_cast<double>(ticks.size());
  };
  summarise(costs.speed_tick, c.speed_mean, c.speed_worst, c.speed_worst_at_s, c.speed_worst_state);
  summarise(costs.load_tick, c.load_mean, c.load_worst, c.load_worst_at_s, c.load_worst_state);
  c.speed_ticks = costs.speed_tick.size();
  c.load_ticks = costs.load_tick.size();
  c.measured = c.speed_ticks > 0;
  return c;
}

namespace {

using detail::FeedChoice;
using detail::FirmwareValues;

// The firmware's load measure as it is configured: the bench judges its K_j in it.
std::optional<identification::LoadMeasureConfig<double>> firmware_measure(rig::VirtualSaw& saw) {
  const auto measure = get_parameter(saw, "load_measure");
  const auto pf0 = get_parameter(saw, "no_load_power_factor");
  const auto rated = get_parameter(saw, "current_base_a");
  const auto i0 = get_parameter(saw, "no_load_current_a");
  if (!measure || !pf0 || !rated || !i0) {
    return std::nullopt;
  }
  return identification::LoadMeasureConfig<double>{
      static_cast<identification::LoadMeasure>(static_cast<int>(*measure)), *i0, *pf0, *rated};
}

std::optional<FirmwareValues> read_values(rig::VirtualSaw& saw) {
  constexpr const char* kNames[] = {
      "entry_feed_m_min",     "entry_length_m",       "max_cut_feed_m_min", "current_setpoint_a",
      "min_cut_feed_m_min",   "overcurrent_margin_a", "overcurrent_time_s", "monitor_feed_m_min",
      "load_time_constant_s", "acceleration_m_s2"};
  double v[std::size(kNames)];
  for (std::size_t i = 0; i < std::size(kNames); ++i) {
    const auto value = get_parameter(saw, kNames[i]);
    if (!value) {
      return std::nullopt;
    }
    v[i] = *value;
  }
  return FirmwareValues{{v[0], v[1], v[2], v[3]}, v[4], {v[5], v[6]}, v[7], v[8], v[9]};
}

// The plant's true T_j and T_N, for what the firmware identifies of them: the speed
// loop's measured on the plant with the PI the firmware is set to.
bool judge_lags(rig::VirtualSaw& saw, RunResult& r) {
  const auto gain = get_parameter(saw, "speed_pi_gain_a_per_rpm");
  const auto integral = get_parameter(saw, "speed_pi_integral_time_s");
  const auto k1 = get_parameter(saw, "feed_per_rpm_m_s");
  if (!gain || !integral || !k1 || !(*k1 > 0.0)) {
    return false;
  }
  const plant_sim::Sawmill& plant = saw.plant();
  r.true_load_lag_s = plant.scenario().saw.load_time_constant_s;
  const double entry_rpm = r.limits.entry_speed_m_min / 60.0 / *k1;
  r.true_entry_lag_s =
      true_entry_lag_s(plant.scenario().saw, plant.log().kj_a_per_rpm(0.0) * entry_rpm);
  r.true_speed_lag_s =
      true_speed_lag_s(plant.drive().parameters(), plant.moving_mass_kg(), {*gain, *integral},
                       entry_rpm, plant.config().measurement.tach_filter_s);
  return true;
}

// False (and r.error) at the first line the firmware refuses.
bool send_all(rig::VirtualSaw& saw, const std::vector<std::string>& lines, RunResult& r) {
  for (const auto& line : lines) {
    const std::string reply = saw.command(line);
    if (reply.rfind("OK", 0) != 0) {
      r.error = "'" + line + "' was refused: " + reply;
      return false;
    }
  }
  return true;
}

// The saw's setpoint, the controller's own settings and then the caller's over the link,
// as an operator would type them; false (and r.error) if the firmware refused one or did
// not start.
bool set_up(rig::VirtualSaw& saw, const plant_sim::Scenario& scenario, Controller controller,
            const std::vector<std::string>& settings, const FeedChoice& choose_feed, RunResult& r,
            std::optional<TrueGain>& gain) {
  if (saw.boot() != hal::Status::ok || saw.command("COMPUTER") != "OK") {
    r.error = saw.link_error().empty() ? "the firmware did not start"
                                       : "the PIL link failed: " + saw.link_error();
    return false;
  }
  saw.run_for_ms(50);
  // The operator's setpoint, and nothing of the plant: the firmware finds the rest.
  std::vector<std::string> setup = {"SET current_setpoint_a " +
                                    link_number(scenario.saw.current_limit_a)};
  const auto blade = blade_settings(scenario);
  setup.insert(setup.end(), blade.begin(), blade.end());
  const auto scanner = scanner_settings(scenario);
  setup.insert(setup.end(), scanner.begin(), scanner.end());
  // The constant feed depends on the limits the settings leave: it is set after them.
  if (controller != Controller::constant_feed) {
    const auto own = controller_setup(controller, scenario, 0.0);
    setup.insert(setup.end(), own.begin(), own.end());
  }
  setup.insert(setup.end(), settings.begin(), settings.end());
  if (!send_all(saw, setup, r)) {
    return false;
  }
  // The oracle holds the firmware to the limits in force now, --set ones included.
  const auto values = read_values(saw);
  if (!values) {
    r.error = "the firmware did not report its limits";
    return false;
  }
  r.limits = values->limits;
  r.limits.blade = scenario.saw.blade;
  r.limits.load_lag_s = scenario.saw.load_time_constant_s;
  r.operator_acceleration_m_s2 = values->acceleration_m_s2;
  const auto measure = firmware_measure(saw);
  if (!measure) {
    r.error = "the firmware did not report its load measure";
    return false;
  }
  gain = TrueGain::for_limit(saw.plant().saw(), *measure, r.limits.current_limit_a);
  r.limits.cut_limit_a = gain->cut_limit_a();
  if (!judge_lags(saw, r)) {
    r.error = "the firmware did not report its speed PI";
    return false;
  }
  std::vector<std::string> start;
  if (controller == Controller::constant_feed) {
    r.constant_feed_m_min = choose_feed(*values);
    start = controller_setup(controller, scenario, r.constant_feed_m_min);
  }
  start.emplace_back("TELEMETRY ON");
  start.push_back(loaded_line(scenario));
  return send_all(saw, start, r);
}

// One row of the trace per telemetry line, with the plant's truth at that moment, and one
// sample of the truth per millisecond for the metrics.
void record_step(rig::VirtualSaw& saw, const TrueGain& gain, bool keep_trace, RunResult& r,
                 std::vector<Sample>& samples, double& kj_estimate) {
  const auto& t = saw.plant().truth();
  const double true_kj = gain.kj_a_per_rpm(t.kj_a_per_rpm, t.speed_rpm);
  const plant_sim::LogProfile& log = saw.plant().log();
  for (const auto& line : saw.take_telemetry()) {
    TraceRow row{};
    if (!parse_telemetry(line, row)) {
      continue;
    }
    // The batch start's estimate is the first that differs from the initial value the
    // entry reports until the batch is in.
    if (row.state == "entry" && r.entry_batch_kj_a_per_rpm == 0.0 && kj_estimate > 0.0 &&
        row.kj_estimate_a_per_rpm != kj_estimate && t.in_wood) {
      r.entry_batch_kj_a_per_rpm = row.kj_estimate_a_per_rpm;
      r.entry_true_kj_a_per_rpm = gain.operating_kj_a_per_rpm(t.kj_a_per_rpm);
    }
    kj_estimate = row.kj_estimate_a_per_rpm;
    if (row.state == "cut") {
      r.identified_no_load_current_a = row.no_load_current_a;
      r.identified_load_lag_s = row.load_lag_s;
      r.identified_speed_lag_s = row.speed_lag_s;
    }
    if (keep_trace) {
      row.true_x_m = t.cut_position_m;
      row.true_feed_m_min = t.feed_m_min;
      row.true_load_current_a = t.load_current_a;
      row.true_kj_a_per_rpm = true_kj;
      const bool in_log = t.cut_position_m >= 0.0 && t.cut_position_m <= log.length_m();
      row.oracle_feed_m_min =
          in_log ? 60.0 * oracle_speed_m_s(log, r.limits, t.cut_position_m) : 0.0;
      r.trace.push_back(row);
    }
  }
  samples.push_back(
      {t.time_s, t.cut_position_m, t.load_current_a, t.feed_m_min / 60.0, true_kj, kj_estimate});
}

// The causal floor on this log and machine, for every run (a population's too): its
// detection after one 5 ms sample, and with a trace also at kLateFloorDelaysS, with the
// drive's acceleration and with the firmware's.
void add_floors(const plant_sim::Sawmill& plant, const plant_sim::LogProfile& log, bool late_too,
                const plant_sim::LogProfile* before, RunResult& r) {
  const DriveAbility drive =
      drive_ability(plant.drive().parameters(), plant.moving_mass_kg(), r.limits.current_limit_a);
  r.floor = causal_floor(log, plant.scenario().saw, r.limits, drive);
  r.floor_computed = true;
  if (!late_too) {
    return;
  }
  for (const double delay_s : kLateFloorDelaysS) {
    r.late_floors.push_back(causal_floor(log, plant.scenario().saw, r.limits, drive, delay_s));
  }
  r.operator_acceleration_m_s2 = std::min(r.operator_acceleration_m_s2, drive.acceleration_m_s2);
  const DriveAbility kept{r.operator_acceleration_m_s2, drive.braking_m_s2, drive.torque_lag_s};
  for (const double delay_s : kLateFloorDelaysS) {
    r.operator_floors.push_back(causal_floor(log, plant.scenario().saw, r.limits, kept, delay_s));
  }
  if (before == nullptr) {
    return;
  }
  for (const PreviewPlan& p : kPreviewPlans) {
    const SpeedCeiling plan = remembered_ceiling(log, *before, r.limits, p, drive.braking_m_s2);
    r.preview_floors.push_back(
        causal_floor(log, plant.scenario().saw, r.limits, drive, kFloorDetectionDelayS, &plan));
  }
}

// From START to the return after the tail stop, within a generous budget.
// `start` is START for a log's first pass, NEXT for each after it.
void cut_the_log(rig::VirtualSaw& saw, const TrueGain& gain, bool keep_trace, RunResult& r,
                 const std::string& start = "START",
                 const plant_sim::LogProfile* before = nullptr) {
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(60000));
  double kj_estimate = 0.0;
  const double start_s = saw.plant().truth().time_s;
  saw.on_step([&] { record_step(saw, gain, keep_trace, r, samples, kj_estimate); });
  const plant_sim::LogProfile& log = saw.plant().log();
  const std::string line = pass_line(start, log.offset_cm());
  if (const std::string reply = saw.command(line); reply != "OK") {
    r.error = "'" + line + "' was refused: " + reply;
    return;
  }
  // Four times the physical limit, plus the approach and the return.
  const double budget_s = 4.0 * oracle_cut_time_s(log, r.limits) + 60.0;
  const auto stopped = [&] {
    const auto s = saw.state();
    return s == firmware::CycleState::set_next_board || s == firmware::CycleState::stopped ||
           s == firmware::CycleState::backup;
  };
  saw.run_until(stopped, budget_s);
  r.returned = saw.state() == firmware::CycleState::set_next_board;
  saw.on_step(nullptr);
  if (!saw.link_error().empty()) {
    r.error = "the PIL link failed: " + saw.link_error();
    return;
  }
  const std::uint32_t latched = saw.latched_faults();
  for (int f = 0; f < firmware::kFaultCount; ++f) {
    if ((latched & (1U << static_cast<unsigned>(f))) != 0U) {
      r.faults.emplace_back(firmware::kFaults[f].name);
      r.stopping_fault =
          r.stopping_fault || firmware::kFaults[f].reaction != firmware::Reaction::warn;
    }
  }
  r.metrics = compute_metrics(samples, log, r.limits);
  r.true_no_load_current_a = saw.plant().saw().no_load_current_a();
  add_floors(saw.plant(), log, keep_trace, before, r);
  r.sim_time_s = saw.plant().truth().time_s - start_s;
}

RunResult run_on(rig::VirtualSaw& saw, const plant_sim::Scenario& scenario, Controller controller,
                 bool keep_trace, const std::vector<std::string>& settings,
                 const FeedChoice& choose_feed) {
  RunResult r;
  saw.keep_telemetry(false);
  saw.keep_link_log(keep_trace);
  std::optional<TrueGain> gain;
  if (set_up(saw, scenario, controller, settings, choose_feed, r, gain)) {
    cut_the_log(saw, *gain, keep_trace, r);
  }
  r.link_log = saw.link_log();
  return r;
}

// Every pass of a whole log, one after the other as a mill cuts them: after each return
// the setworks moves the log to the next plane and the bench sends NEXT. A pass that
// does not come back ends the breakdown.
std::vector<RunResult> run_passes_on(rig::VirtualSaw& saw, const plant_sim::Scenario& scenario,
                                     Controller controller, bool keep_trace,
                                     const std::vector<std::string>& settings) {
  std::vector<RunResult> passes(1);
  saw.keep_telemetry(false);
  saw.keep_link_log(keep_trace);
  std::optional<TrueGain> gain;
  if (!set_up(saw, scenario, controller, settings, {}, passes[0], gain)) {
    passes[0].link_log = saw.link_log();
    return passes;
  }
  const auto timed_cut = [&](RunResult& r, const std::string& start,
                             const plant_sim::LogProfile* before) {
    const auto wall_start = std::chrono::steady_clock::now();
    cut_the_log(saw, *gain, keep_trace, r, start, before);
    r.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  timed_cut(passes[0], "START", nullptr);
  const std::size_t count = plant_sim::LogProfile::passes(scenario.log);
  for (std::size_t k = 1; k < count && completed_without_stop(passes.back()); ++k) {
    const plant_sim::LogProfile before = saw.plant().log();
    saw.plant().set_pass(k);
    RunResult next;
    next.limits = passes.front().limits;
    timed_cut(next, "NEXT", &before);
    passes.push_back(std::move(next));
  }
  passes.back().link_log = saw.link_log();
  return passes;
}

}  // namespace

namespace detail {

// One run on the target: a fresh firmware, booted, set up, and the log cut.
RunResult run_once(const plant_sim::Scenario& scenario, Controller controller, bool keep_trace,
                   const std::vector<std::string>& settings, const Target& target,
                   const FeedChoice& choose_feed) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto wall_time_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  if (!target.qemu) {
    rig::SimulatedSaw saw(scenario);
    RunResult r = run_on(saw, scenario, controller, keep_trace, settings, choose_feed);
    r.wall_time_s = wall_time_s();
    return r;
  }
  QemuSaw saw(scenario, {}, target.qemu_options);
  RunResult r = run_on(saw, scenario, controller, keep_trace, settings, choose_feed);
  r.wall_time_s = wall_time_s();
  if (r.error.empty()) {
    r.costs = summarise_costs(saw.tick_costs(), target.qemu_options.icount_shift);
    r.tick_costs = saw.tick_costs();
  }
  return r;
}

}  // namespace detail

std::vector<RunResult> run_passes(const plant_sim::Scenario& scenario, Controller controller,
                                  bool keep_trace, const std::vector<std::string>& settings,
                                  const Target& target) {
  if (!target.qemu) {
    rig::SimulatedSaw saw(scenario);
    return run_passes_on(saw, scenario, controller, keep_trace, settings);
  }
  QemuSaw saw(scenario, {}, target.qemu_options);
  return run_passes_on(saw, scenario, controller, keep_trace, settings);
}

bool completed_without_stop(const RunResult& r) {
  return r.error.empty() && r.returned && !r.stopping_fault;
}

RunResult run_scenario(const plant_sim::Scenario& scenario, Controller controller, bool keep_trace,
                       const std::vector<std::string>& settings, const Target& target) {
  if (controller == Controller::constant_feed) {
    return detail::run_constant_feed(scenario, keep_trace, settings, target);
  }
  return detail::run_once(scenario, controller, keep_trace, settings, target, {});
}

}  // namespace bench

// The fault matrix's runner: one case from boot to the normal cycle after it, with the
// pass conditions checked every simulated millisecond (bench/fault_matrix.hpp).
#include "bench/fault_matrix.hpp"

#include <bit>
#include <cmath>
#include <map>
#include <sstream>

#include "bench/mill_link.hpp"
#include "firmware/parameter_storage.hpp"
#include "firmware/parameter_table.hpp"

namespace bench {
namespace {

using firmware::CycleState;

constexpr double kStandstillRpm = 5.0;
// The entry feed may lead its 8 m/min limit by the tachometer's ripple, no more: 2 %,
// the interlock property test's margin.
constexpr double kEntryFeedTolerance = 0.02;
// A normal cycle after recovery takes the fault-free cycle's time, within this.
constexpr double kCycleTimeTolerance = 0.10;

std::string fault_names(std::uint32_t mask) {
  std::string names;
  for (int i = 0; i < firmware::kFaultCount; ++i) {
    if ((mask & (1U << static_cast<unsigned>(i))) != 0U) {
      names += (names.empty() ? "" : ", ") + std::string(firmware::kFaults[i].name);
    }
  }
  return names;
}

// Bit for bit, parameter by parameter (the table is every field that is stored).
bool same_parameters(const firmware::Config& a, const firmware::Config& b) {
  for (const firmware::ParameterInfo& p : firmware::kParameters) {
    if (p.field.word(a) != p.field.word(b)) {
      return false;
    }
  }
  return true;
}

bool moving_phase(CycleState s) {
  return s == CycleState::approach || s == CycleState::entry || s == CycleState::cut ||
         s == CycleState::tail_stop || s == CycleState::return_to_entry ||
         s == CycleState::return_to_loading || s == CycleState::set_next_board;
}

class CaseRun {
 public:
  CaseRun(const FaultCase& c, const plant_sim::Scenario& scenario)
      : case_(c), nominal_(scenario), scenario_(adapted(c, scenario)), saw_(scenario_) {
    result_.fault = c.fault;
    result_.phase = c.phase;
    result_.expected = c.expected;
    result_.budget_ms = c.budget_ms;
  }

  CaseResult run() {
    saw_.keep_telemetry(false);
    saw_.on_step([this] { watch(); });
    if (setup() && drive_to_phase()) {
      observe();
      if (recover()) {
        next_cycle();
      }
    }
    check_store();
    if (both_directions_) {
      fail("forward and reverse were both asserted");
    }
    if (entry_overspeed_m_min_ > 0.0) {
      fail("entry feed " + link_number(entry_overspeed_m_min_) + " m/min, above its limit");
    }
    result_.pass = result_.failures.empty();
    return std::move(result_);
  }

  // The fault-free cycle's duration on this scenario, from START to idle again.
  static double reference_cycle_s(const plant_sim::Scenario& s);

 private:
  static plant_sim::Scenario adapted(const FaultCase& c, plant_sim::Scenario s) {
    if (c.adapt_scenario) {
      c.adapt_scenario(s);
    }
    return s;
  }
  void fail(std::string why) { result_.failures.push_back(std::move(why)); }
  double now_ms() const {
    return static_cast<double>(saw_.board().now().since_boot().count_us()) / 1e3;
  }

  // The per-millisecond pass conditions.
  void watch() {
    const auto c = saw_.board().outputs();
    both_directions_ = both_directions_ || (c.drive_forward && c.drive_reverse);
    if (saw_.state() == CycleState::entry) {
      const double feed = saw_.plant().truth().feed_m_min;
      if (feed > entry_limit_m_min_ * (1.0 + kEntryFeedTolerance) &&
          feed > entry_overspeed_m_min_) {
        entry_overspeed_m_min_ = feed;
      }
    }
  }

  bool expect_ok(const std::string& line) {
    const std::string reply = saw_.command(line);
    if (reply.rfind("OK", 0) != 0) {
      fail("'" + line + "' answered '" + reply + "'");
      return false;
    }
    return true;
  }
  bool wait_for(CycleState s, double max_s, const std::function<bool()>& also = nullptr) {
    if (saw_.run_until([&] { return saw_.state() == s && (!also || also()); }, max_s)) {
      return true;
    }
    fail(std::string("never reached ") + firmware::name(s) + " (in " +
         firmware::name(saw_.state()) + ", faults: " + fault_names(saw_.latched_faults()) + ")");
    return false;
  }

  // Boot, this saw's values, saved twice so that both copies hold them.
  bool setup() {
    if (saw_.boot() != hal::Status::ok) {
      fail("the firmware did not start");
      return false;
    }
    const plant_sim::SawSpec& s = scenario_.saw;
    for (const std::string& line :
         {std::string("COMPUTER"), "SET current_setpoint_a " + link_number(s.current_limit_a),
          std::string("SAVE"), std::string("SAVE"), std::string("LOADED")}) {
      if (!expect_ok(line)) {
        return false;
      }
    }
    saved_ = saw_.firmware().staged_config();
    entry_limit_m_min_ = static_cast<double>(saved_.entry_feed_m_min);
    saw_.run_for_ms(50);
    return true;
  }

  bool drive_to_phase() {
    switch (case_.phase) {
      case Phase::idle:
        return true;
      case Phase::approach:
        return expect_ok("START") && wait_for(CycleState::approach, 10.0) && under_way();
      case Phase::entry:
        return expect_ok("START") && wait_for(CycleState::entry, 30.0) && run(100);
      case Phase::cut:
        return expect_ok("START") && wait_for(CycleState::cut, 60.0, [&] {
                 return saw_.plant().truth().cut_position_m > 1.0;
               });
      case Phase::tail_stop:
        return expect_ok("START") && wait_for(CycleState::tail_stop, 90.0);
      case Phase::return_to_entry:
        return expect_ok("START") && wait_for(CycleState::return_to_entry, 90.0) && under_way();
      case Phase::backup: {
        if (!(expect_ok("START") && wait_for(CycleState::cut, 60.0, [&] {
                return saw_.plant().truth().cut_position_m > 1.0;
              }))) {
          return false;
        }
        // The operator takes the cut over on the analog backup at the feed it had.
        auto& console = saw_.plant().console();
        console.backup_direction = 1;
        console.backup_speed_rpm = saw_.plant().truth().speed_rpm;
        return expect_ok("BACKUP") && run(300);
      }
    }
    return false;
  }
  // A move begins at standstill, in the direction dead time: inject once it is moving.
  bool under_way() {
    if (saw_.run_until([&] { return std::abs(saw_.plant().truth().speed_rpm) > 100.0; }, 10.0)) {
      return true;
    }
    fail("the carriage never got under way");
    return false;
  }
  bool run(int ms) {
    saw_.run_for_ms(ms);
    return true;
  }

  Observed classify(bool moving_at_injection) const {
    const auto c = saw_.board().outputs();
    const std::uint32_t fresh = saw_.latched_faults() & ~faults_before_;
    const CycleState s = saw_.state();
    // A carriage already at rest (a hold) goes from stopping to stopped, drive off, in one
    // tick: stopped with the computer deselected is a stop, not the backup.
    const bool stopped = s == CycleState::stopping || s == CycleState::stopped;
    if (case_.phase == Phase::backup ? fresh != 0U && !c.computer_selected
                                     : !c.computer_selected && !stopped) {
      return Observed::backup;
    }
    if (stopped) {
      // Released while the carriage still moves: the drive went off, it did not stop it.
      const bool released = !c.drive_forward && !c.drive_reverse;
      const bool still_moving = std::abs(saw_.plant().truth().speed_rpm) > kStandstillRpm;
      return released && moving_at_injection && still_moving && stop_seen_at_ms_ < 0.0
                 ? Observed::drive_off
                 : Observed::stop;
    }
    if (s == CycleState::hold && fresh != 0U) {
      return Observed::hold;
    }
    return fresh != 0U ? Observed::warn : Observed::none;
  }

  void observe() {
    faults_before_ = saw_.latched_faults();
    const bool moving = std::abs(saw_.plant().truth().speed_rpm) > kStandstillRpm;
    case_.inject(saw_);  // may run the plant to where the cause appears (a knot)
    const double t0 = now_ms();
    Observed seen = Observed::none;
    for (double t = 0.0; t <= case_.observe_ms;) {
      const Observed o = case_.observe_result ? case_.observe_result(saw_) : classify(moving);
      if (o == Observed::stop && stop_seen_at_ms_ < 0.0) {
        stop_seen_at_ms_ = t;
      }
      if (o != Observed::none && seen == Observed::none) {
        seen = o;
      }
      if (o == case_.expected && result_.latency_ms < 0.0) {
        result_.latency_ms = t;
      }
      saw_.run_for_ms(1);
      t = now_ms() - t0;
    }
    const Observed final_o = case_.observe_result ? case_.observe_result(saw_) : classify(moving);
    if (case_.expected == Observed::none) {
      result_.latency_ms = -1.0;  // nothing to time
    }
    result_.observed = case_.expected != Observed::none && result_.latency_ms >= 0.0
                           ? case_.expected
                           : (seen != Observed::none ? seen : final_o);
    const std::uint32_t fresh = saw_.latched_faults() & ~faults_before_;
    result_.latched = fault_names(fresh);
    if (result_.observed != case_.expected) {
      fail(std::string("reaction ") + name(result_.observed) + ", expected " +
           name(case_.expected));
    } else if (case_.expected != Observed::none && result_.latency_ms > case_.budget_ms) {
      fail("latency " + link_number(result_.latency_ms) + " ms over its budget");
    }
    if (case_.expected_fault && (fresh & firmware::bit(*case_.expected_fault)) == 0U) {
      fail(std::string("did not latch ") + firmware::info(*case_.expected_fault).name);
    }
    if (!case_.expected_fault && case_.expected == Observed::none && fresh != 0U) {
      fail("latched " + fault_names(fresh) + " for a fault it must tolerate");
    }
  }

  // The cause goes, the operator resets and brings the carriage home: idle, log loaded.
  bool recover() {
    if (case_.clear) {
      case_.clear(saw_);
    }
    saw_.run_for_ms(100);
    const bool in_backup = saw_.state() == CycleState::backup;
    if (in_backup) {
      auto& console = saw_.plant().console();
      console.backup_direction = 0;
      console.backup_speed_rpm = 0.0;
    }
    if (saw_.state() == CycleState::stopping && !wait_for(CycleState::stopped, 20.0)) {
      return false;
    }
    // The operator resets a stopped machine: the carriage at rest, as it stands there.
    if (!moving_phase(saw_.state()) &&
        !saw_.run_until([&] { return std::abs(saw_.plant().truth().speed_rpm) < 1.0; }, 20.0)) {
      fail("the carriage did not come to rest");
      return false;
    }
    if (!expect_ok("RESET")) {
      return false;
    }
    if (in_backup) {
      if (!expect_ok("COMPUTER")) {
        return false;
      }
      saw_.run_for_ms(50);
    }
    const CycleState s = saw_.state();
    if (s == CycleState::stopped) {
      if (!(expect_ok("HOME") && wait_for(CycleState::idle, 60.0))) {
        return false;
      }
    } else if (moving_phase(s)) {
      // A tolerated fault: the cycle goes on to its end.
      if (!(wait_for(CycleState::set_next_board, 90.0) && expect_ok("DONE") &&
            wait_for(CycleState::idle, 60.0))) {
        return false;
      }
    } else if (s != CycleState::idle) {
      fail(std::string("after RESET the cycle is in ") + firmware::name(s));
      return false;
    }
    if (case_.adapt_scenario) {
      saw_.plant().load_log(nominal_.log);  // the next log is a normal one
    }
    if (!expect_ok("LOADED")) {
      return false;
    }
    if (saw_.latched_faults() != 0U) {
      fail("still latched after RESET: " + fault_names(saw_.latched_faults()));
      return false;
    }
    return true;
  }

  void next_cycle() {
    const double t0 = now_ms();
    std::uint32_t seen = 0;
    saw_.on_step([&] {
      watch();
      seen |= saw_.latched_faults();
    });
    if (expect_ok("START") && wait_for(CycleState::set_next_board, 90.0) && expect_ok("DONE") &&
        wait_for(CycleState::idle, 60.0)) {
      const double took_s = (now_ms() - t0) / 1e3;
      const double reference_s = reference_cycle_s(nominal_);
      if (std::abs(took_s - reference_s) > kCycleTimeTolerance * reference_s) {
        fail("the next cycle took " + link_number(took_s) + " s, a normal one " +
             link_number(reference_s) + " s");
      }
    }
    saw_.on_step([this] { watch(); });
    if (seen != 0U) {
      fail("the next cycle latched " + fault_names(seen));
    }
  }

  // Nothing stored is lost: the store still loads what was saved.
  void check_store() {
    if (!saw_.board().parameter_store().powered()) {
      saw_.board().parameter_store().restore_power();
    }
    firmware::ParameterStorage storage(saw_.board().parameter_store());
    const firmware::LoadResult loaded = storage.load();
    if (loaded.outcome != firmware::StoreOutcome::loaded ||
        !same_parameters(loaded.config, saved_)) {
      fail("the store no longer holds the saved parameters");
    }
  }

  const FaultCase& case_;
  plant_sim::Scenario nominal_;
  plant_sim::Scenario scenario_;
  rig::SimulatedSaw saw_;
  CaseResult result_;
  firmware::Config saved_{};
  double entry_limit_m_min_ = 8.0;
  double entry_overspeed_m_min_ = 0.0;
  bool both_directions_ = false;
  std::uint32_t faults_before_ = 0;
  double stop_seen_at_ms_ = -1.0;
};

double CaseRun::reference_cycle_s(const plant_sim::Scenario& s) {
  static std::map<std::string, double> cache;
  const auto it = cache.find(s.name);
  if (it != cache.end()) {
    return it->second;
  }
  FaultCase none{
      "none",  Phase::idle, Observed::none, std::nullopt, 0.0, 0.0, [](rig::SimulatedSaw&) {},
      nullptr, nullptr,     nullptr};
  rig::SimulatedSaw saw(s);
  saw.keep_telemetry(false);
  double took = 0.0;
  if (saw.boot() == hal::Status::ok && saw.command("COMPUTER") == "OK") {
    saw.command("SET current_setpoint_a " + link_number(s.saw.current_limit_a));
    saw.command("LOADED");
    saw.run_for_ms(50);
    const double t0 = static_cast<double>(saw.board().now().since_boot().count_us()) / 1e6;
    saw.command("START");
    saw.run_until([&] { return saw.state() == CycleState::set_next_board; }, 90.0);
    saw.command("DONE");
    saw.run_until([&] { return saw.state() == CycleState::idle; }, 60.0);
    took = static_cast<double>(saw.board().now().since_boot().count_us()) / 1e6 - t0;
  }
  cache[s.name] = took;
  return took;
}

}  // namespace

const char* name(Phase p) {
  constexpr const char* kNames[] = {"idle",      "approach", "entry", "cut",
                                    "tail stop", "return",   "backup"};
  return kNames[static_cast<int>(p)];
}

const char* name(Observed o) {
  constexpr const char* kNames[] = {"none",   "warn",        "stop", "drive off",
                                    "backup", "save failed", "hold"};
  return kNames[static_cast<int>(o)];
}

CaseResult run_case(const FaultCase& c, const plant_sim::Scenario& scenario) {
  return CaseRun(c, scenario).run();
}

MatrixTotals totals(const std::vector<CaseResult>& results) {
  MatrixTotals t;
  for (const CaseResult& r : results) {
    ++t.cases;
    (r.pass ? t.passed : t.failed) += 1;
  }
  return t;
}

}  // namespace bench

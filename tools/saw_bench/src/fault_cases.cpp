// The fault matrix's cases (docs/reliability.md): what is injected, in which phases, and
// the reaction each must give. Budgets are firmware/faults.hpp's latency plus the
// detection time the configuration sets (debounce, stuck and lost times, timeouts).
#include <deque>
#include <memory>
#include <random>

#include "fault_cases.hpp"

namespace bench::cases {
namespace {

struct Channel {
  const char* name;
  Sensor fake;
  double noise_sigma;  // 5x the plant's saw current noise; 4 and 80 converter counts
  double delay_reads;  // how stale a delayed reading is, in 5 ms reads
};
const Channel kSaw{"saw current", &board::sim::SimBoard::saw_current_fake, 1.0, 4};
const Channel kTach{"tachometer", &board::sim::SimBoard::tachometer_fake, 2.0, 1};
const Channel kArmature{"DC current", &board::sim::SimBoard::armature_current_fake, 2.0, 4};

using Transform = std::function<double(double)>;

// Each transform keeps its own state, so one case cannot leak into another.
Transform open() {
  return [](double) { return 0.0; };
}
Transform shorted() {
  return [](double) { return 1e6; };  // past full scale: the converter reads its top count
}
Transform stuck() {
  auto held = std::make_shared<std::optional<double>>();
  return [held](double v) {
    if (!held->has_value()) {
      *held = v;
    }
    return **held;
  };
}
Transform noisy(double sigma) {
  auto rng = std::make_shared<std::mt19937>(7U);
  return [rng, sigma](double v) { return v + std::normal_distribution<double>(0.0, sigma)(*rng); };
}
// One full-scale sample every 50 reads (250 ms).
Transform spikes() {
  auto reads = std::make_shared<int>(0);
  return [reads](double v) { return ++*reads % 50 == 0 ? 1e6 : v; };
}
Transform delayed(double reads) {
  auto history = std::make_shared<std::deque<double>>();
  return [history, reads](double v) {
    history->push_back(v);
    if (static_cast<double>(history->size()) > reads + 1.0) {
      history->pop_front();
    }
    return history->front();
  };
}
// A loose contact: open for 4 reads (20 ms) of every 50.
Transform intermittent() {
  auto reads = std::make_shared<int>(0);
  return [reads](double v) { return ++*reads % 50 < 4 ? 0.0 : v; };
}

FaultCase sensor_case(const Channel& ch, const char* mode, Transform t, Phase p, Expect e,
                      std::optional<Fault> f, double budget_ms, double observe_ms = 1000.0) {
  const Sensor fake = ch.fake;
  return {std::string(ch.name) + " " + mode,
          p,
          e,
          f,
          budget_ms,
          observe_ms,
          [fake, t](rig::SimulatedSaw& s) { (s.board().*fake)().set_fault(t); },
          [fake](rig::SimulatedSaw& s) { (s.board().*fake)().clear_fault(); },
          nullptr,
          nullptr};
}

// Reaction budgets [ms]: each depends on the channel and the check, never on the phase.
struct SensorBudgets {
  double saw_rail_ms;
  double tach_rail_ms;
  double tach_lost_ms;
  double tach_leap_ms;
  double armature_rail_ms;
  double saw_stuck_ms;
};

// The saw current: any rail is a sensor fault, handed over to the backup.
void add_saw_current_cases(std::vector<FaultCase>& cases, Phase p, const SensorBudgets& b) {
  cases.push_back(sensor_case(kSaw, "open", open(), p, Expect::backup, Fault::saw_current_sensor,
                              b.saw_rail_ms));
  cases.push_back(sensor_case(kSaw, "shorted", shorted(), p, Expect::backup,
                              Fault::saw_current_sensor, b.saw_rail_ms));
  if (p == Phase::cut) {
    cases.push_back(sensor_case(kSaw, "stuck", stuck(), p, Expect::backup,
                                Fault::saw_current_sensor, b.saw_stuck_ms, 6000.0));
  } else {
    cases.push_back(sensor_case(kSaw, "stuck", stuck(), p, Expect::none, std::nullopt, 0.0));
  }
  cases.push_back(
      sensor_case(kSaw, "noisy", noisy(kSaw.noise_sigma), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kSaw, "spikes", spikes(), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(
      sensor_case(kSaw, "delayed", delayed(kSaw.delay_reads), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kSaw, "intermittent", intermittent(), p, Expect::backup,
                              Fault::saw_current_sensor, b.saw_rail_ms + 250.0));
}

// The tachometer: a rail anywhere; a leap to 0 rpm (open, a loose contact) wherever the
// carriage moves, the backup's moves included; frozen where a planned move runs.
void add_tachometer_cases(std::vector<FaultCase>& cases, Phase p, const SensorBudgets& b) {
  const bool at_speed = p != Phase::idle;
  const auto leap_fault = at_speed ? std::optional(Fault::tachometer) : std::nullopt;
  const Expect leap_reaction = at_speed ? stop_kind(p, true) : Expect::none;
  cases.push_back(sensor_case(kTach, "open", open(), p, leap_reaction, leap_fault, b.tach_leap_ms));
  cases.push_back(sensor_case(kTach, "shorted", shorted(), p, stop_kind(p, true), Fault::tachometer,
                              b.tach_rail_ms));
  cases.push_back(
      sensor_case(kTach, "stuck", stuck(), p, moving(p) ? stop_kind(p, true) : Expect::none,
                  moving(p) ? std::optional(Fault::tachometer) : std::nullopt, b.tach_lost_ms));
  cases.push_back(
      sensor_case(kTach, "noisy", noisy(kTach.noise_sigma), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kTach, "spikes", spikes(), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kTach, "delayed", delayed(kTach.delay_reads), p, Expect::none,
                              std::nullopt, 0.0));
  cases.push_back(sensor_case(kTach, "intermittent", intermittent(), p, leap_reaction, leap_fault,
                              b.tach_leap_ms));
}

// The DC (armature) current feeds only the lost-tachometer check and the backup's
// tracking: a rail stops the cycle; anything inside the range goes unnoticed, and
// harmlessly.
void add_armature_current_cases(std::vector<FaultCase>& cases, Phase p, const SensorBudgets& b) {
  cases.push_back(sensor_case(kArmature, "open", open(), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kArmature, "shorted", shorted(), p, stop_kind(p, false),
                              Fault::armature_current_sensor, b.armature_rail_ms));
  cases.push_back(sensor_case(kArmature, "stuck", stuck(), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kArmature, "noisy", noisy(kArmature.noise_sigma), p, Expect::none,
                              std::nullopt, 0.0));
  cases.push_back(sensor_case(kArmature, "spikes", spikes(), p, Expect::none, std::nullopt, 0.0));
  cases.push_back(sensor_case(kArmature, "delayed", delayed(kArmature.delay_reads), p, Expect::none,
                              std::nullopt, 0.0));
  cases.push_back(
      sensor_case(kArmature, "intermittent", intermittent(), p, Expect::none, std::nullopt, 0.0));
}

}  // namespace

void add_sensor_cases(std::vector<FaultCase>& cases) {
  // A frozen tachometer is caught by 1.5 A s of drive current above 10 A pushed against
  // it: in the cut, where the drive carries little more than the cutting force, the speed
  // PI winds up there only as the feed moves, and on paper-fig6 the feed moves most at
  // the knot, 0.2 m past the injection: the charge comes in the PID's swings before it
  // and the braking for it, through the +-10 A where nothing counts (369 ms measured
  // with the knot watch on whole cycles, 419 ms on half cycles): 0.15 s beyond the
  // lost-time rule's.
  const SensorBudgets budgets{
      budget(Fault::saw_current_sensor, 3 * kPeriodMs),
      budget(Fault::tachometer, 3 * kPeriodMs),
      budget(Fault::tachometer, ms(kDefaults.tach_lost_time_s)) + 150.0,
      budget(Fault::tachometer, 3 * kPeriodMs),
      budget(Fault::armature_current_sensor, 3 * kPeriodMs),
      budget(Fault::saw_current_sensor, ms(kDefaults.sensor_stuck_time_s)) + 2000.0,
  };
  for (Phase p : kPhases) {
    add_saw_current_cases(cases, p, budgets);
    add_tachometer_cases(cases, p, budgets);
    add_armature_current_cases(cases, p, budgets);
  }
}

}  // namespace bench::cases

namespace bench {

std::vector<FaultCase> fault_cases() {
  using namespace cases;
  std::vector<FaultCase> cases;
  add_sensor_cases(cases);
  add_machine_cases(cases);
  add_link_and_loop_cases(cases);
  add_store_cases(cases);
  return cases;
}

}  // namespace bench

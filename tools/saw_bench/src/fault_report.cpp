// The fault matrix as docs/reliability.md prints it, and the no-false-trip campaign.
#include <cmath>
#include <sstream>

#include "bench/fault_matrix.hpp"
#include "bench/population.hpp"

namespace bench {
namespace {

std::string latency(const CaseResult& r) {
  if (r.expected == Observed::none || r.expected == Observed::save_failed) {
    return "-";
  }
  if (r.latency_ms < 0.0) {
    return "never";
  }
  std::ostringstream out;
  out << static_cast<long>(std::lround(r.latency_ms)) << " / "
      << static_cast<long>(std::lround(r.budget_ms));
  return out.str();
}

std::string escape(std::string text) {
  for (char& c : text) {
    c = c == '|' ? '/' : c;
  }
  return text;
}

}  // namespace

std::string matrix_markdown(const std::vector<CaseResult>& results) {
  const MatrixTotals t = totals(results);
  std::ostringstream out;
  out << "| # | fault | phase | expected | observed | latched | latency / budget, ms | result |\n"
      << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int n = 0;
  for (const CaseResult& r : results) {
    out << "| " << ++n << " | " << r.fault << " | " << name(r.phase) << " | " << name(r.expected)
        << " | " << name(r.observed) << " | " << (r.latched.empty() ? "-" : r.latched) << " | "
        << latency(r) << " | ";
    if (r.pass) {
      out << "pass";
    } else {
      out << "**FAIL**:";
      for (const std::string& f : r.failures) {
        out << " " << escape(f) << ";";
      }
    }
    out << " |\n";
  }
  out << "\n**" << t.cases << " cases: " << t.passed << " passed, " << t.failed << " failed.**\n";
  return out.str();
}

FalseTripResult run_false_trip_campaign(std::uint64_t periods, std::uint64_t seed,
                                        const plant_sim::Scenario& saw_from) {
  FalseTripResult r;
  constexpr std::int64_t kPeriodUs = 5000;
  constexpr int kBoardsPerLog = 3;
  // Logs with scattered knots only: a hard band after a soft stretch can overload the saw
  // for real, which is a true trip and not what this campaign looks for.
  PopulationRanges knots_only;
  knots_only.features = false;
  while (r.periods < periods) {
    const plant_sim::Scenario log = random_log(seed, r.logs, saw_from, knots_only);
    rig::SimulatedSaw saw(log);
    saw.keep_telemetry(false);
    const std::string tag = "log " + std::to_string(r.logs);
    ++r.logs;
    const auto t0_us = saw.board().now().since_boot().count_us();
    bool ok = saw.boot() == hal::Status::ok && saw.command("COMPUTER") == "OK";
    for (const std::string& line :
         {"SET current_setpoint_a " + std::to_string(log.saw.current_limit_a),
          std::string("LOADED"), std::string("START")}) {
      ok = ok && saw.command(line).rfind("OK", 0) == 0;
    }
    for (int board = 0; ok && board < kBoardsPerLog; ++board) {
      ok = saw.run_until(
          [&] {
            return saw.state() == firmware::CycleState::set_next_board ||
                   saw.latched_faults() != 0U;
          },
          120.0);
      ok = ok && saw.latched_faults() == 0U;
      if (ok) {
        ++r.cycles;
        ok = saw.command(board + 1 < kBoardsPerLog ? "NEXT" : "DONE") == "OK";
      }
    }
    ok = ok && saw.run_until(
                   [&] {
                     return saw.state() == firmware::CycleState::idle || saw.latched_faults() != 0U;
                   },
                   120.0);
    r.periods +=
        static_cast<std::uint64_t>((saw.board().now().since_boot().count_us() - t0_us) / kPeriodUs);
    if (!ok || saw.latched_faults() != 0U) {
      ++r.false_trips;
      std::string faults;
      for (int i = 0; i < firmware::kFaultCount; ++i) {
        if ((saw.latched_faults() & (1U << static_cast<unsigned>(i))) != 0U) {
          faults += std::string(faults.empty() ? "" : ", ") + firmware::kFaults[i].name;
        }
      }
      r.trips.push_back(tag + ": " + (faults.empty() ? "the cycle did not complete" : faults) +
                        " in " + firmware::name(saw.state()));
    }
  }
  return r;
}

}  // namespace bench

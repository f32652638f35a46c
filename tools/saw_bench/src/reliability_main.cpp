// saw-reliability: runs the fault matrix and the no-false-trip campaign, prints them, and
// with --doc writes them into docs/reliability.md between their markers (the rest of
// that file belongs to other tools and to people).
//
//   saw-reliability [--matrix] [--false-trips PERIODS] [--seed S] [--only TEXT] [--doc FILE]
//
// Exit status: 0 every case passed and nothing tripped, 1 a case failed or a false trip,
// 2 usage.
#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/fault_matrix.hpp"

namespace {

constexpr const char* kPaperScenario = SAW_SOURCE_DIR "/tools/scenarios/paper-fig6.json";

// Replaces what lies between <!-- key:begin --> and <!-- key:end --> in `text`.
bool replace_section(std::string& text, const std::string& key, const std::string& body) {
  const std::string begin = "<!-- " + key + ":begin -->";
  const std::string end = "<!-- " + key + ":end -->";
  const auto b = text.find(begin);
  const auto e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    return false;
  }
  text.replace(b + begin.size(), e - b - begin.size(), "\n" + body);
  return true;
}

int usage() {
  std::cerr << "usage: saw-reliability [--matrix] [--false-trips PERIODS] [--seed S] "
               "[--only TEXT] [--doc FILE]\n";
  return 2;
}

struct Args {
  bool matrix = false;
  std::uint64_t periods = 0;
  std::uint64_t seed = 1;
  std::string only;
  std::string doc;
};

// Nothing when the command line is a usage error.
std::optional<Args> parse_args(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--matrix") {
      args.matrix = true;
    } else if (a == "--false-trips" && has_value) {
      args.periods = std::stoull(argv[++i]);
    } else if (a == "--seed" && has_value) {
      args.seed = std::stoull(argv[++i]);
    } else if (a == "--only" && has_value) {
      args.only = argv[++i];
    } else if (a == "--doc" && has_value) {
      args.doc = argv[++i];
    } else {
      return std::nullopt;
    }
  }
  if (!args.matrix && args.periods == 0) {
    return std::nullopt;
  }
  return args;
}

// What a run prints, kept for the doc, and whether it failed.
struct Report {
  std::string text;
  bool failed = false;
};

// As each case fails, so that a long matrix shows its failures before the table.
void print_failure(const bench::CaseResult& r) {
  std::cerr << "FAIL " << r.fault << " in " << bench::name(r.phase) << ":";
  for (const auto& f : r.failures) {
    std::cerr << ' ' << f << ';';
  }
  std::cerr << '\n';
}

Report run_matrix(const std::string& only, const plant_sim::Scenario& paper) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<bench::CaseResult> results;
  for (const bench::FaultCase& c : bench::fault_cases()) {
    if (!only.empty() && c.fault.find(only) == std::string::npos) {
      continue;
    }
    results.push_back(bench::run_case(c, paper));
    const bench::CaseResult& r = results.back();
    if (!r.pass) {
      print_failure(r);
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Report report{bench::matrix_markdown(results), bench::totals(results).failed > 0};
  std::cout << report.text << "(" << wall_s << " s)\n";
  return report;
}

Report run_false_trips(std::uint64_t periods, std::uint64_t seed,
                       const plant_sim::Scenario& paper) {
  const auto r = bench::run_false_trip_campaign(periods, seed, paper);
  std::ostringstream out;
  out << r.periods << " control periods of 5 ms ("
      << static_cast<double>(r.periods) * 0.005 / 3600.0 << " h of operation): " << r.logs
      << " random logs (seed " << seed << "), " << r.cycles << " boards cut, **" << r.false_trips
      << " false trips**.\n";
  for (const auto& t : r.trips) {
    out << "- " << t << '\n';
  }
  Report report{out.str(), r.false_trips > 0};
  std::cout << report.text;
  return report;
}

// False when the doc lacks a section's markers; the doc is then left as it was.
bool update_doc(const Args& args, const std::string& matrix_text, const std::string& trips_text) {
  std::ifstream in(args.doc);
  std::stringstream text;
  text << in.rdbuf();
  std::string updated = text.str();
  if ((args.matrix && !replace_section(updated, "matrix", matrix_text)) ||
      (args.periods > 0 && !replace_section(updated, "false-trips", trips_text))) {
    return false;
  }
  std::ofstream(args.doc) << updated;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Args> args = parse_args(argc, argv);
  if (!args) {
    return usage();
  }
  const auto paper = plant_sim::load_scenario_file(kPaperScenario);
  if (!paper.scenario) {
    std::cerr << "saw-reliability: " << paper.error << '\n';
    return 2;
  }
  bool failed = false;
  std::string matrix_text;
  std::string trips_text;
  if (args->matrix) {
    const Report matrix = run_matrix(args->only, *paper.scenario);
    matrix_text = matrix.text;
    failed = failed || matrix.failed;
  }
  if (args->periods > 0) {
    const Report trips = run_false_trips(args->periods, args->seed, *paper.scenario);
    trips_text = trips.text;
    failed = failed || trips.failed;
  }
  if (!args->doc.empty() && !update_doc(*args, matrix_text, trips_text)) {
    std::cerr << "saw-reliability: " << args->doc << " lacks its section markers\n";
    return 2;
  }
  return failed ? 1 : 0;
}

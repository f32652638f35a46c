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
#include <sstream>
#include <string>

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

}  // namespace

int main(int argc, char** argv) {
  bool matrix = false;
  std::uint64_t periods = 0;
  std::uint64_t seed = 1;
  std::string only;
  std::string doc;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--matrix") {
      matrix = true;
    } else if (a == "--false-trips" && has_value) {
      periods = std::stoull(argv[++i]);
    } else if (a == "--seed" && has_value) {
      seed = std::stoull(argv[++i]);
    } else if (a == "--only" && has_value) {
      only = argv[++i];
    } else if (a == "--doc" && has_value) {
      doc = argv[++i];
    } else {
      return usage();
    }
  }
  if (!matrix && periods == 0) {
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
  if (matrix) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<bench::CaseResult> results;
    for (const bench::FaultCase& c : bench::fault_cases()) {
      if (!only.empty() && c.fault.find(only) == std::string::npos) {
        continue;
      }
      results.push_back(bench::run_case(c, *paper.scenario));
      const bench::CaseResult& r = results.back();
      if (!r.pass) {
        std::cerr << "FAIL " << r.fault << " in " << bench::name(r.phase) << ":";
        for (const auto& f : r.failures) {
          std::cerr << ' ' << f << ';';
        }
        std::cerr << '\n';
      }
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    matrix_text = bench::matrix_markdown(results);
    failed = failed || bench::totals(results).failed > 0;
    std::cout << matrix_text << "(" << wall_s << " s)\n";
  }
  if (periods > 0) {
    const auto r = bench::run_false_trip_campaign(periods, seed, *paper.scenario);
    std::ostringstream out;
    out << r.periods << " control periods of 5 ms ("
        << static_cast<double>(r.periods) * 0.005 / 3600.0 << " h of operation): " << r.logs
        << " random logs (seed " << seed << "), " << r.cycles << " boards cut, **" << r.false_trips
        << " false trips**.\n";
    for (const auto& t : r.trips) {
      out << "- " << t << '\n';
    }
    trips_text = out.str();
    failed = failed || r.false_trips > 0;
    std::cout << trips_text;
  }
  if (!doc.empty()) {
    std::ifstream in(doc);
    std::stringstream text;
    text << in.rdbuf();
    std::string updated = text.str();
    if ((matrix && !replace_section(updated, "matrix", matrix_text)) ||
        (periods > 0 && !replace_section(updated, "false-trips", trips_text))) {
      std::cerr << "saw-reliability: " << doc << " lacks its section markers\n";
      return 2;
    }
    std::ofstream(doc) << updated;
  }
  return failed ? 1 : 0;
}

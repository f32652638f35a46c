// The saw-bench command line: parsed into Options, or refused with a message. Kept apart
// from main() so that every refusal is tested.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/machine_spread.hpp"
#include "bench/run.hpp"

namespace bench {

// Exit status of saw-bench.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;      // unknown option or target, malformed scenario
inline constexpr int kExitRunFailed = 3;  // an unprovoked fault, a missing expected one,
                                          // a cycle that did not complete, unwritable output

enum class Mode { single, population, help };

struct Options {
  Mode mode = Mode::single;
  std::string scenario_path;
  std::vector<Controller> controllers;  // one for a single run; any for a population
  std::string out_dir;
  std::string target = "host";  // host, or qemu (single runs)
  std::string image;            // qemu: the PIL image; empty for the default
  int icount_shift = 6;         // qemu: -icount shift
  bool plot = true;
  bool all_passes = false;  // --passes all: every pass of a whole log's setworks
  // Extra operator-link lines from --set name=value, sent after the controller's own.
  std::vector<std::string> settings;
  int population = 0;  // logs
  std::uint64_t seed = 1;
  int threads = 2;
  // none: the paper's saw for every log; mill: each run draws its machine as well.
  Spread spread = Spread::none;
  // mill: the logs have hardness profiles and whorls of knots too (bench/log_features.hpp);
  // knots: scattered knots only, the logs of the populations before them.
  bool log_features = true;
};

struct ParsedCommandLine {
  std::optional<Options> options;
  std::string error;  // why not, for the usage message
};

// args excludes the program name.
ParsedCommandLine parse_command_line(const std::vector<std::string>& args);

const char* usage_text();

}  // namespace bench

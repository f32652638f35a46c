#include "bench/cli.hpp"

#include <algorithm>
#include <charconv>
#include <optional>
#include <string>
#include <string_view>

namespace bench {
namespace {

// --population and --seed take plain unsigned decimal numbers; "12x" and "-3" are refused.
template <typename T>
bool parse_unsigned(const std::string& text, T& out) {
  if (text.empty() || text[0] == '-' || text[0] == '+') {
    return false;
  }
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc{} && r.ptr == text.data() + text.size();
}

// "all", or a comma-separated list of controller names without repeats.
bool parse_controllers(const std::string& text, std::vector<Controller>& out, std::string& error) {
  out.clear();
  if (text == "all") {
    out.assign(std::begin(kControllers), std::end(kControllers));
    return true;
  }
  std::string_view rest = text;
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const auto c = parse_controller(item);
    if (!c) {
      error = "unknown controller '" + std::string(item) +
              "' (self-tuning, fixed-pid, constant-feed, paper-literal or all)";
      return false;
    }
    for (Controller seen : out) {
      if (seen == *c) {
        error = "controller '" + std::string(item) + "' given twice";
        return false;
      }
    }
    out.push_back(*c);
    if (comma == std::string_view::npos) {
      return true;
    }
    rest.remove_prefix(comma + 1);
  }
}

bool takes_value(const std::string& a) {
  return a == "--scenario" || a == "--controller" || a == "--out" || a == "--target" ||
         a == "--set" || a == "--population" || a == "--seed" || a == "--threads" ||
         a == "--image" || a == "--icount-shift" || a == "--spread" || a == "--logs" ||
         a == "--passes";
}

// What the options said that Options does not keep but the checks after them need.
struct Given {
  std::string controllers;  // parsed only once every option is in
  bool have_seed = false;
  bool have_spread = false;
  bool have_logs = false;
};

// Why option `a` refuses value `v`, if it does.
std::optional<std::string> take_value(const std::string& a, const std::string& v, Options& o,
                                      Given& given) {
  if (a == "--scenario") {
    o.scenario_path = v;
  } else if (a == "--controller") {
    given.controllers = v;
  } else if (a == "--out") {
    o.out_dir = v;
  } else if (a == "--target") {
    if (v != "host" && v != "qemu") {
      return "unknown target '" + v + "' (host or qemu)";
    }
    o.target = v;
  } else if (a == "--image") {
    o.image = v;
  } else if (a == "--icount-shift") {
    if (!parse_unsigned(v, o.icount_shift) || o.icount_shift > 10) {
      return "--icount-shift wants 0 to 10, got '" + v + "'";
    }
  } else if (a == "--set") {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size() ||
        v.find_first_of(" \t") != std::string::npos) {
      return "--set wants name=value, got '" + v + "'";
    }
    o.settings.push_back("SET " + v.substr(0, eq) + " " + v.substr(eq + 1));
  } else if (a == "--population") {
    if (!parse_unsigned(v, o.population) || o.population < 1) {
      return "--population wants a whole number of logs, got '" + v + "'";
    }
    o.mode = Mode::population;
  } else if (a == "--spread") {
    if (v != "none" && v != "mill") {
      return "--spread wants none or mill, got '" + v + "'";
    }
    o.spread = v == "mill" ? Spread::mill : Spread::none;
    given.have_spread = true;
  } else if (a == "--logs") {
    if (v != "knots" && v != "mill") {
      return "--logs wants knots or mill, got '" + v + "'";
    }
    o.log_features = v == "mill";
    given.have_logs = true;
  } else if (a == "--passes") {
    if (v != "all" && v != "first") {
      return "--passes wants all or first, got '" + v + "'";
    }
    o.all_passes = v == "all";
  } else if (a == "--seed") {
    if (!parse_unsigned(v, o.seed)) {
      return "--seed wants a non-negative whole number, got '" + v + "'";
    }
    given.have_seed = true;
  } else {  // --threads
    if (!parse_unsigned(v, o.threads) || o.threads < 1 || o.threads > 64) {
      return "--threads wants 1 to 64, got '" + v + "'";
    }
  }
  return std::nullopt;
}

// Options that are each well-formed can still not make a run together.
std::optional<std::string> check_together(Options& o, const Given& given) {
  if (given.controllers.empty()) {
    return "--controller is required";
  }
  std::string error;
  if (!parse_controllers(given.controllers, o.controllers, error)) {
    return error;
  }
  if (o.out_dir.empty()) {
    return "--out is required";
  }
  if (o.mode == Mode::population) {
    if (!o.scenario_path.empty()) {
      return "--population draws its own logs; it takes no --scenario";
    }
    if (!given.have_seed) {
      return "--population needs --seed, so that the logs can be drawn again";
    }
    if (o.target != "host") {
      return "a population runs on the host target (--target qemu takes a --scenario)";
    }
    if (o.all_passes && std::find(o.controllers.begin(), o.controllers.end(),
                                  Controller::constant_feed) != o.controllers.end()) {
      return "--passes all does not take constant-feed: its feed is searched over whole runs";
    }
  } else {
    if (o.scenario_path.empty()) {
      return "--scenario is required (or --population)";
    }
    if (o.controllers.size() != 1) {
      return "a scenario run takes one controller";
    }
    if (given.have_seed) {
      return "--seed is for --population; a scenario carries its own sensors.seed";
    }
    if (given.have_spread) {
      return "--spread is for --population; a scenario describes its own machine";
    }
    if (given.have_logs) {
      return "--logs is for --population; a scenario describes its own log";
    }
    if (o.all_passes && o.controllers.front() == Controller::constant_feed) {
      return "--passes all does not take constant-feed: its feed is searched over whole runs";
    }
  }
  if (o.target != "qemu" && !o.image.empty()) {
    return "--image is for --target qemu";
  }
  return std::nullopt;
}

}  // namespace

const char* usage_text() {
  return "usage: saw-bench --scenario FILE.json --controller C --out DIR [--target host|qemu]\n"
         "                 [--image PIL.elf] [--icount-shift N] [--no-plot] [--set name=value]...\n"
         "                 [--passes first|all]\n"
         "       saw-bench --population N --seed S --controller C[,C...]|all --out DIR\n"
         "                 [--threads T] [--spread none|mill] [--logs mill|knots]\n"
         "                 [--passes first|all]\n"
         "                 [--set name=value]...\n"
         "  C: self-tuning, fixed-pid, constant-feed, paper-literal\n"
         "  --spread mill draws each run's saw motor, wheels, carriage and sensors too\n"
         "  --logs knots draws scattered knots only, without the default's hardness profiles\n"
         "    and whorls\n"
         "  --set sends 'SET name value' over the operator link after the controller's setup\n"
         "  --passes all cuts every pass of a whole log's setworks, NEXT between them (the\n"
         "    default, first, cuts its first pass only); with --population, each log is a\n"
         "    whole log, and its run is the whole breakdown\n"
         "  --target qemu runs the mps2-an386 PIL image (default: the cortex-m4 preset's)\n"
         "    under qemu-system-arm in lockstep, -icount shift=N (default 6)\n"
         "exit status: 0 ok, 2 usage or malformed scenario, 3 run failed (docs/bench.md);\n"
         "  a population counts its failed runs in population.json and exits 3 only when a\n"
         "  run could not be set up\n";
}

ParsedCommandLine parse_command_line(const std::vector<std::string>& args) {
  Options o;
  Given given;
  const auto refuse = [](std::string why) {
    return ParsedCommandLine{std::nullopt, std::move(why)};
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      o.mode = Mode::help;
      return {o, {}};
    }
    if (a == "--no-plot") {
      o.plot = false;
      continue;
    }
    if (!takes_value(a)) {
      return refuse("unknown option '" + a + "'");
    }
    if (i + 1 >= args.size() || args[i + 1].empty()) {
      return refuse(a + " needs a value");
    }
    const std::string& v = args[++i];
    if (auto why = take_value(a, v, o, given)) {
      return refuse(std::move(*why));
    }
  }
  if (auto why = check_together(o, given)) {
    return refuse(std::move(*why));
  }
  return {o, {}};
}

}  // namespace bench

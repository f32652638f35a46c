// The constant-feed controller's search (docs/bench.md, "The constant feed"): whole runs
// at one feed each, searched to the largest that passes.
#include <optional>
#include <string>
#include <vector>

#include "run_once.hpp"

namespace bench::detail {
namespace {

// How finely the constant feed is searched [m/min].
constexpr double kConstantFeedResolutionMMin = 0.25;

bool sets_constant_feed(const std::vector<std::string>& settings) {
  return std::any_of(settings.begin(), settings.end(), [](const std::string& line) {
    return line.rfind("SET monitor_feed_m_min ", 0) == 0;
  });
}

}  // namespace

// The largest constant feed that takes the log through without a stopping fault, over
// whole runs (docs/bench.md); the result is the run at that feed, or at the lowest feed
// when none passes.
RunResult run_constant_feed(const plant_sim::Scenario& scenario, bool keep_trace,
                            const std::vector<std::string>& settings, const Target& target) {
  const Controller c = Controller::constant_feed;
  if (sets_constant_feed(settings)) {  // the caller's feed: nothing to search
    return run_once(scenario, c, keep_trace, settings, target,
                    [](const FirmwareValues& v) { return v.monitor_feed_m_min; });
  }
  ConstantFeedSearch stats;
  // The first trial reports the limits in force; its feed is the guess from them.
  RunResult trial = run_once(scenario, c, keep_trace, settings, target, [&](const auto& v) {
    stats.low_m_min = v.min_cut_feed_m_min;
    stats.high_m_min = v.limits.max_feed_m_min;
    // The values are read before the controller's own settings, which hold it to the
    // overload level for kConstantFeedOverloadS.
    const OvercurrentTrip trip{v.trip.margin_a, kConstantFeedOverloadS};
    const double guess =
        constant_feed_guess_m_min(scenario.log, scenario.saw.load_coefficient_a_per_rpm_cm,
                                  v.limits, trip, v.load_time_constant_s);
    stats.guess_m_min = std::clamp(guess, stats.low_m_min, stats.high_m_min);
    return stats.guess_m_min;
  });
  FeedSearch search(stats.low_m_min, stats.high_m_min, kConstantFeedResolutionMMin);
  RunResult chosen;
  for (double feed = trial.constant_feed_m_min;;) {
    stats.sim_time_s += trial.sim_time_s;
    stats.wall_time_s += trial.wall_time_s;
    if (!trial.error.empty()) {  // the bench cannot run the log at all: no search
      trial.search = stats;
      return trial;
    }
    const bool passed = completed_without_stop(trial);
    search.record(feed, passed);
    if (passed || !search.found()) {
      chosen = std::move(trial);
    }
    const std::optional<double> next = search.next();
    if (!next) {
      break;
    }
    feed = *next;
    trial = run_once(scenario, c, keep_trace, settings, target,
                     [feed](const FirmwareValues&) { return feed; });
  }
  stats.trials = search.trials();
  stats.found = search.found();
  chosen.search = stats;
  return chosen;
}

}  // namespace bench::detail

// Inside the bench's runs (run.cpp): one run of a fresh firmware, and the constant-feed
// search that makes whole runs of it (constant_feed_run.cpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/constant_feed.hpp"
#include "bench/run.hpp"
#include "plant_sim/scenario.hpp"

namespace bench::detail {

// How long the constant feed may stay over the overload level [s]: the single hard trip's
// time before the graded protection.
constexpr double kConstantFeedOverloadS = 0.2;

// The firmware's values once every setting is in: the oracle's limits, and what the
// constant-feed search needs.
struct FirmwareValues {
  RunLimits limits;
  double min_cut_feed_m_min;
  OvercurrentTrip trip;
  double monitor_feed_m_min;
  double load_time_constant_s;
  double acceleration_m_s2;  // the carriage's, in the cut
};

// The constant-feed controller's feed, chosen from the firmware's values in force.
using FeedChoice = std::function<double(const FirmwareValues&)>;

// One run on the target: a fresh firmware, booted, set up, and the log cut.
RunResult run_once(const plant_sim::Scenario& scenario, Controller controller, bool keep_trace,
                   const std::vector<std::string>& settings, const Target& target,
                   const FeedChoice& choose_feed);

// The largest constant feed that takes the log through without a stopping fault, over
// whole runs (docs/bench.md).
RunResult run_constant_feed(const plant_sim::Scenario& scenario, bool keep_trace,
                            const std::vector<std::string>& settings, const Target& target);

}  // namespace bench::detail

// The preview floor (docs/bench.md, "The preview floor"): the causal floor given, as
// well, the best that a memory of the pass before can know of this one's knots. The pass
// before's knots, each as much harder than its clear wood as it was (its knot excess, so
// normalised for the cut's height and the wood around it), are taken to lie where they
// lay then, give or take a window; over the window the plan is the feed this pass's clear
// wood allows with that excess, approached at the drive's braking. The floor may not
// exceed the plan, and reacts to what it meets as the causal floor does. So it stands
// for any preview of the pass before that knows each remembered knot's depth exactly and
// its place to within the window, and a feedback loop as fast as physics allows.
#pragma once

#include "bench/causal_floor.hpp"
#include "plant_sim/log_profile.hpp"

namespace bench {

// How a preview plans: the half-width of the window around each remembered knot, and the
// share of its remembered excess the plan brakes for (the rest left to the feedback).
struct PreviewPlan {
  double window_m;
  double depth_share;
};

// Windows from none up to the 13 cm spread of a whorl's onsets between planes on
// whorled-log (docs/bench.md), braking for all of the remembered excess or a share of it:
// the map of the trade-off that docs/bench.md, "The preview floor", tabulates.
inline constexpr PreviewPlan kPreviewPlans[] = {{0.0, 1.0},   {0.0, 0.25},  {0.04, 0.25},
                                                {0.08, 0.25}, {0.10, 0.06}, {0.10, 0.2},
                                                {0.13, 0.06}, {0.13, 1.0}};

// The plan on this pass `log` from the pass before `before`: the speed this pass's clear
// wood, made harder by the share of the hardest remembered excess within the window,
// allows under the oracle's limit, and the braking envelope ahead of it at
// `braking_m_s2`; no bound where nothing is remembered.
SpeedCeiling remembered_ceiling(const plant_sim::LogProfile& log,
                                const plant_sim::LogProfile& before, const RunLimits& limits,
                                const PreviewPlan& plan, double braking_m_s2);

}  // namespace bench

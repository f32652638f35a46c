// The plant's root finder: it finds the root of a monotone function to the bracket's
// tolerance, in a handful of evaluations, and gives the right end when there is none.
#include "plant_sim/monotone_root.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using plant_sim::kMonotoneRootMaxEvaluations;
using plant_sim::solve_monotone;

// Counts the evaluations a solve makes of f.
template <typename F>
struct Counted {
  F f;
  int* calls;
  double operator()(double x) const {
    ++*calls;
    return f(x);
  }
};
template <typename F>
Counted<F> counted(F f, int* calls) {
  return Counted<F>{f, calls};
}

TEST(SolveMonotone, FindsTheRootOfAnIncreasingCurveToTheTolerance) {
  int calls = 0;
  const auto cube = counted([](double x) { return x * x * x + x; }, &calls);
  const double x = solve_monotone(cube, 10.0, 0.0, 5.0, true);
  EXPECT_NEAR(x, 2.0, 1e-13);
  EXPECT_LE(calls, 16);  // bisection: 50
}

TEST(SolveMonotone, FindsTheRootOfADecreasingCurve) {
  int calls = 0;
  const auto decay = counted([](double x) { return std::exp(-x); }, &calls);
  const double x = solve_monotone(decay, 0.25, 0.0, 10.0, false);
  EXPECT_NEAR(x, std::log(4.0), 1e-13);
  EXPECT_LE(calls, 16);
}

TEST(SolveMonotone, HoldsItsCountOnACurveRegulaFalsiAloneCrawlsOn) {
  // Flat and then steep: plain regula falsi keeps one end for hundreds of steps here.
  int calls = 0;
  const auto steep = counted([](double x) { return std::pow(x, 12.0); }, &calls);
  const double x = solve_monotone(steep, 0.5, 0.0, 1.0, true);
  EXPECT_NEAR(x, std::pow(0.5, 1.0 / 12.0), 1e-13);
  EXPECT_LE(calls, 20);
}

TEST(SolveMonotone, GivesTheNearerEndWhenTheBracketHoldsNoRoot) {
  const auto line = [](double x) { return 2.0 * x; };
  EXPECT_EQ(solve_monotone(line, 100.0, 0.0, 1.0, true), 1.0);  // never reaches it
  EXPECT_EQ(solve_monotone(line, -1.0, 0.0, 1.0, true), 0.0);   // already past it
  EXPECT_EQ(solve_monotone(line, 3.0, 0.0, 1.0, false), 0.0);   // decreasing: past it
  EXPECT_EQ(solve_monotone(line, 0.0, 0.0, 1.0, true), 0.0);    // the root at an end
}

TEST(SolveMonotone, EndsAtAStepByHalving) {
  // A step: no secant helps, and halving ends it at the step.
  int calls = 0;
  const auto step = counted([](double x) { return x < 0.3 ? 0.0 : 1.0; }, &calls);
  const double x = solve_monotone(step, 0.5, 0.0, 1.0, true);
  EXPECT_NEAR(x, 0.3, 1e-13);
  EXPECT_LT(calls, kMonotoneRootMaxEvaluations);
}

}  // namespace

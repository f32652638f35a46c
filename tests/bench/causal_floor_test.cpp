// The causal floor on hand-made logs, on the in-model (first-order) saw where its peak
// can be worked out on paper, and the drive's ability from its parameters; and the
// preview floor: the plan a remembered knot gives (its depth, its window, the braking
// before it), and the floor under it, where a knot remembered in its place is cut at the
// limit and one that is not there costs time.
#include "bench/causal_floor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "bench/preview_floor.hpp"

namespace {

using bench::kFeedPerRpmMS;
using bench::RunLimits;

constexpr double kKappa = 0.001196;  // A/rpm per cm
constexpr double kLagS = 0.15;
constexpr double kLimitA = 17.9;
constexpr RunLimits kLimits{8.0, 0.15, 80.0, kLimitA};
constexpr bench::DriveAbility kDrive{2.0, 3.0};

plant_sim::SawSpec first_order_saw() {
  plant_sim::SawSpec s{kLimitA, 18.0, kKappa, kLagS};
  s.model = plant_sim::SawModel::first_order;
  s.ripple_fraction = 0.0;
  return s;
}

plant_sim::LogSpec uniform_log(double length_m, double diameter_cm) {
  return {length_m, diameter_cm, diameter_cm, 1.0, {}, {}, 1.0, {}, {}, {}};
}

TEST(CausalFloor, AUniformLogIsCutAtTheLimitWithNoOvercurrent) {
  const plant_sim::LogProfile log(uniform_log(4.0, 30.0), kKappa);
  const bench::Metrics m = bench::causal_floor(log, first_order_saw(), kLimits, kDrive);
  ASSERT_TRUE(m.cut_complete);
  // Out of the entry the feed rises to the limit's at 2 m/s^2 and the load follows it
  // from below: nothing over the limit, and throughput short of 1 only by the ramp.
  EXPECT_LT(m.overcurrent_a_s, 1e-6);
  EXPECT_LE(m.current_peak_a, kLimitA + 1e-6);
  EXPECT_GT(m.throughput_ratio, 0.97);
  EXPECT_LT(m.throughput_ratio, 1.0);
}

TEST(CausalFloor, AStepInKjPeaksWhereThePaperSaysItMust) {
  // A hard band of 1.5x from 2 m: the feed holds 5 ms, then brakes at 3 m/s^2 from
  // v1 to v1 / 1.5; the load, at the limit L before, heads for 1.5 L through the lag.
  // With u(t) = 1.5 L v(t) / v1, after the delay d the input falls at s = 1.5 L a / v1 and
  // I(d) = 1.5 L - 0.5 L e^(-d/T). I peaks where dI/dt = 0, which is where I = u:
  //   e^(-theta/T) = s T / (1.5 L + s T - I(d)),   peak = 1.5 L - s theta.
  plant_sim::LogSpec spec = uniform_log(4.0, 30.0);
  spec.knots = {{2.0, 1.0, 1.5}};
  const plant_sim::LogProfile log(spec, kKappa);
  const bench::Metrics m = bench::causal_floor(log, first_order_saw(), kLimits, kDrive);
  ASSERT_TRUE(m.cut_complete);
  const double v1 = kFeedPerRpmMS * kLimitA / (kKappa * 30.0);
  const double d = bench::kFloorDetectionDelayS;
  const double s = 1.5 * kLimitA * kDrive.braking_m_s2 / v1;
  const double at_d = 1.5 * kLimitA - 0.5 * kLimitA * std::exp(-d / kLagS);
  const double theta = kLagS * std::log((1.5 * kLimitA + s * kLagS - at_d) / (s * kLagS));
  ASSERT_LT(theta, (v1 - v1 / 1.5) / kDrive.braking_m_s2);  // during the braking
  EXPECT_NEAR(m.current_peak_a, 1.5 * kLimitA - s * theta, 0.02);
  EXPECT_GT(m.overcurrent_a_s, 0.0);
}

TEST(CausalFloor, ALaterDetectionCostsMore) {
  plant_sim::LogSpec spec = uniform_log(4.0, 30.0);
  spec.knots = {{2.0, 0.06, 1.8}};
  const plant_sim::LogProfile log(spec, kKappa);
  const auto soon = bench::causal_floor(log, first_order_saw(), kLimits, kDrive, 0.005);
  const auto late = bench::causal_floor(log, first_order_saw(), kLimits, kDrive, 0.045);
  EXPECT_LT(soon.current_peak_a, late.current_peak_a - 0.5);
  EXPECT_LT(soon.current_rms_error_a, late.current_rms_error_a);
}

TEST(CausalFloor, TheDrivesTorqueLagCostsAtMostAsMuchAsThatDelay) {
  // Behind a first-order lag the braking ramp is never further behind than the lag
  // itself, and is behind from the start: the peak lies between the instant drive's at
  // the same detection and the instant drive's detecting one lag later.
  plant_sim::LogSpec spec = uniform_log(4.0, 30.0);
  spec.knots = {{2.0, 0.06, 1.8}};
  const plant_sim::LogProfile log(spec, kKappa);
  constexpr double kLag = 0.0133;
  const bench::DriveAbility lagging{kDrive.acceleration_m_s2, kDrive.braking_m_s2, kLag};
  const double d = bench::kFloorDetectionDelayS;
  const auto instant = bench::causal_floor(log, first_order_saw(), kLimits, kDrive, d);
  const auto later = bench::causal_floor(log, first_order_saw(), kLimits, kDrive, d + kLag);
  const auto lagged = bench::causal_floor(log, first_order_saw(), kLimits, lagging, d);
  ASSERT_TRUE(lagged.cut_complete);
  EXPECT_GT(lagged.current_peak_a, instant.current_peak_a + 0.1);
  EXPECT_LT(lagged.current_peak_a, later.current_peak_a);
  EXPECT_GT(lagged.overcurrent_a_s, instant.overcurrent_a_s);
  EXPECT_LT(lagged.overcurrent_a_s, later.overcurrent_a_s);
}

TEST(CausalFloor, WithTheTorqueLagAUniformLogStillHasNoOvercurrent) {
  const plant_sim::LogProfile log(uniform_log(4.0, 30.0), kKappa);
  const bench::DriveAbility lagging{kDrive.acceleration_m_s2, kDrive.braking_m_s2, 0.0133};
  const bench::Metrics m = bench::causal_floor(log, first_order_saw(), kLimits, lagging);
  ASSERT_TRUE(m.cut_complete);
  EXPECT_LT(m.overcurrent_a_s, 1e-6);
}

TEST(DriveAbility, TheCurrentLimitsTorqueOnTheWholeInertia) {
  // The paper's drive: 1.297 N m/A at 82 A on a radius of 9.36 mm, 11.4 kN; the shaft's
  // 0.11 kg m^2 is 1 256 kg at the rails. Friction and feed force brake and hold back.
  const plant_sim::DriveParameters drive;
  const auto a = bench::drive_ability(drive, 1500.0, 0.0);
  const double r = drive.carriage.effective_radius_m();
  const double force = drive.motor.torque_nm_per_a() * 82.0 / r;
  const double mass = 1500.0 + 0.11 / (r * r);
  const double friction = 0.01 * 1500.0 * 9.81;
  EXPECT_NEAR(a.acceleration_m_s2, (force - friction) / mass, 1e-9);
  EXPECT_NEAR(a.braking_m_s2, (force + friction) / mass, 1e-9);
  const auto cutting = bench::drive_ability(drive, 1500.0, 17.9);
  EXPECT_LT(cutting.acceleration_m_s2, a.acceleration_m_s2);
  EXPECT_GT(cutting.braking_m_s2, a.braking_m_s2);
  EXPECT_DOUBLE_EQ(a.torque_lag_s, drive.converter.current_loop_lag_s);
}

// The preview floor (preview_floor.hpp) on the same saw: a 4 m log of 30 cm.
constexpr double kDiameterCm = 30.0;

plant_sim::LogProfile log_with(std::vector<plant_sim::Knot> knots) {
  plant_sim::LogSpec spec = uniform_log(4.0, kDiameterCm);
  spec.knots = std::move(knots);
  return {spec, kKappa};
}

// The feed the limit allows in this log's clear wood made `excess` harder.
double speed_at(double excess) {
  return kFeedPerRpmMS * kLimitA / (kKappa * kDiameterCm * (1.0 + excess));
}

TEST(PreviewFloor, NothingRememberedBoundsNothing) {
  const auto c = bench::remembered_ceiling(log_with({}), log_with({}), kLimits, {0.1, 1.0}, 3.0);
  for (const double x : {0.0, 1.0, 3.99}) {
    EXPECT_TRUE(std::isinf(c.at(x))) << x;
  }
  EXPECT_TRUE(std::isinf(c.at(-0.1)));
  EXPECT_TRUE(std::isinf(c.at(5.0)));
}

TEST(PreviewFloor, ARememberedKnotsPlanIsItsDepthItsWindowAndTheBrakingBefore) {
  const plant_sim::LogProfile knotted = log_with({{2.0, 0.1, 1.8}});
  const auto exact = bench::remembered_ceiling(log_with({}), knotted, kLimits, {0.0, 1.0}, 3.0);
  EXPECT_NEAR(exact.at(2.05), speed_at(0.8), 1e-9);
  EXPECT_TRUE(std::isinf(exact.at(2.2)));  // past the knot the feed is free again
  // Before it, the speed the carriage can brake from at 3 m/s^2 in time, to the plan's
  // millimetre (at 0.82 m/s, 4 mm/s).
  const double v = speed_at(0.8);
  EXPECT_NEAR(exact.at(1.9), std::sqrt(v * v + 2.0 * 3.0 * 0.1), 5e-3);
  // A 5 cm window holds the knot's feed 5 cm either side of it.
  const auto wide = bench::remembered_ceiling(log_with({}), knotted, kLimits, {0.05, 1.0}, 3.0);
  EXPECT_NEAR(wide.at(1.96), v, 1e-9);
  EXPECT_NEAR(wide.at(2.14), v, 1e-9);
  EXPECT_TRUE(std::isinf(wide.at(2.16)));
  // A share brakes for that share of the excess.
  const auto shallow = bench::remembered_ceiling(log_with({}), knotted, kLimits, {0.0, 0.25}, 3.0);
  EXPECT_NEAR(shallow.at(2.05), speed_at(0.2), 1e-9);
}

TEST(PreviewFloor, AKnotRememberedInItsPlaceIsCutAtTheLimit) {
  const plant_sim::LogProfile knotted = log_with({{2.0, 0.1, 1.8}});
  const bench::Metrics reactive = bench::causal_floor(knotted, first_order_saw(), kLimits, kDrive);
  const auto plan = bench::remembered_ceiling(knotted, knotted, kLimits, {0.0, 1.0}, 3.0);
  const bench::Metrics previewed = bench::causal_floor(knotted, first_order_saw(), kLimits, kDrive,
                                                       bench::kFloorDetectionDelayS, &plan);
  ASSERT_TRUE(previewed.cut_complete);
  EXPECT_GT(reactive.current_peak_a, kLimitA + 1.0);
  EXPECT_LT(previewed.current_peak_a, kLimitA + 0.01);
  EXPECT_LT(previewed.overcurrent_a_s, 0.01 * reactive.overcurrent_a_s);
  // The oracle's time less the ramps: braking before the knot is what the oracle does.
  EXPECT_GT(previewed.throughput_ratio, reactive.throughput_ratio - 0.01);
}

TEST(PreviewFloor, ARememberedKnotThatIsNotThereCostsTimeOnly) {
  const plant_sim::LogProfile clear = log_with({});
  const auto plan =
      bench::remembered_ceiling(clear, log_with({{2.0, 0.1, 1.8}}), kLimits, {0.05, 1.0}, 3.0);
  const bench::Metrics free = bench::causal_floor(clear, first_order_saw(), kLimits, kDrive);
  const bench::Metrics held = bench::causal_floor(clear, first_order_saw(), kLimits, kDrive,
                                                  bench::kFloorDetectionDelayS, &plan);
  EXPECT_LT(held.overcurrent_a_s, 1e-6);
  EXPECT_LT(held.throughput_ratio, free.throughput_ratio - 0.005);
}

}  // namespace

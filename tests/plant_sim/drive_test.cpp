// The DC carriage drive on its own: current loop, direction enables, limits and stops.
#include "plant_sim/drive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using plant_sim::CarriageDrive;
using plant_sim::DriveParameters;
using plant_sim::DriveTerminals;

constexpr double kDt = 1e-4;
constexpr double kMassKg = 1700.0;

DriveTerminals forward(double reference_a) {
  DriveTerminals t;
  t.run_forward = true;
  t.current_reference_a = reference_a;
  return t;
}

DriveTerminals reverse(double reference_a) {
  DriveTerminals t;
  t.run_reverse = true;
  t.current_reference_a = reference_a;
  return t;
}

void run(CarriageDrive& d, const DriveTerminals& t, double seconds, double force_n = 0.0) {
  const auto steps = std::lround(seconds / kDt);
  for (long i = 0; i < steps; ++i) {
    d.step(kDt, t, force_n, kMassKg);
  }
}

TEST(CarriageDrive, CurrentLoopLagIsTwiceTds) {
  CarriageDrive d(DriveParameters{});
  const double reference = 20.0;
  const double lag = 2.0 * 0.00667;
  double t63 = -1.0;
  for (int i = 1; i <= 1000 && t63 < 0.0; ++i) {
    d.step(kDt, forward(reference), 0.0, kMassKg);
    if (d.state().armature_current_a >= reference * (1.0 - std::exp(-1.0))) {
      t63 = i * kDt;
    }
  }
  EXPECT_NEAR(t63, lag, 0.02 * lag);
}

// The Sawmill steps the drive at plant_sim::kStepS. Against a 50x finer step, the speed
// trajectory after a current step (the fastest thing the speed loop sees) differs by under
// 1 % of its peak: about a half-step time shift, 0.25 ms in a 5 ms control period.
TEST(CarriageDrive, ThePlantStepIsFineEnough) {
  constexpr double kFineS = 1e-5;
  constexpr double kCoarseS = 5e-4;
  constexpr int kRatio = 50;
  const auto reference = [](double t_s) { return forward(t_s < 0.05 ? 30.0 : 5.0); };
  CarriageDrive fine(DriveParameters{});
  CarriageDrive coarse(DriveParameters{});
  double peak_rpm = 0.0;
  double worst_rpm = 0.0;
  for (int k = 0; k < 400; ++k) {  // 0.2 s
    const double t_s = k * kCoarseS;
    coarse.step(kCoarseS, reference(t_s), 600.0, kMassKg);
    for (int i = 0; i < kRatio; ++i) {
      fine.step(kFineS, reference(t_s + i * kFineS), 600.0, kMassKg);
    }
    peak_rpm = std::max(peak_rpm, fine.state().speed_rpm);
    worst_rpm = std::max(worst_rpm, std::abs(coarse.state().speed_rpm - fine.state().speed_rpm));
  }
  ASSERT_GT(peak_rpm, 20.0);
  EXPECT_LT(worst_rpm, 0.01 * peak_rpm) << "peak " << peak_rpm;
}

TEST(CarriageDrive, AcceleratesInTheSelectedDirectionOnly) {
  CarriageDrive d(DriveParameters{});
  double previous = 0.0;
  for (int i = 0; i < 5000; ++i) {  // 0.5 s forward at 40 A
    d.step(kDt, forward(40.0), 0.0, kMassKg);
    ASSERT_GE(d.state().speed_rpm, previous);
    previous = d.state().speed_rpm;
  }
  EXPECT_GT(d.state().speed_rpm, 100.0);
  EXPECT_GT(d.state().position_m, 0.0);

  // Forward selected but a negative reference from standstill: nothing moves.
  CarriageDrive still(DriveParameters{});
  run(still, forward(-40.0), 0.5);
  EXPECT_EQ(still.state().speed_rpm, 0.0);
  EXPECT_EQ(still.state().position_m, 0.0);
  // Reverse selected with a positive reference: nothing moves either.
  run(still, reverse(40.0), 0.5);
  EXPECT_EQ(still.state().speed_rpm, 0.0);
  // Reverse with a negative reference: backwards.
  run(still, reverse(-40.0), 0.3);
  EXPECT_LT(still.state().speed_rpm, -50.0);
  EXPECT_LT(still.state().position_m, 0.0);
}

TEST(CarriageDrive, BrakingStopsAtStandstillAndNeverReverses) {
  CarriageDrive d(DriveParameters{});
  run(d, forward(60.0), 0.6);
  ASSERT_GT(d.state().speed_rpm, 500.0);
  double lowest = 1e9;
  for (int i = 0; i < 20000; ++i) {  // full braking current with forward still selected
    d.step(kDt, forward(-82.0), 0.0, kMassKg);
    lowest = std::min(lowest, d.state().speed_rpm);
  }
  EXPECT_EQ(d.state().speed_rpm, 0.0);
  EXPECT_GE(lowest, 0.0);
}

TEST(CarriageDrive, TopSpeedIsBoundByTheConverterVoltage) {
  DriveParameters p;
  CarriageDrive d(p);
  run(d, forward(82.0), 4.0);
  const double no_load_top = p.converter.max_voltage_v / p.motor.emf_v_per_rpm();
  EXPECT_LT(d.state().speed_rpm, no_load_top);
  EXPECT_GT(d.state().speed_rpm, 0.9 * p.motor.rated_speed_rpm);
  EXPECT_LE(std::abs(d.state().armature_voltage_v), p.converter.max_voltage_v + 1e-9);
}

TEST(CarriageDrive, StopsAtTheForwardLimitSwitch) {
  CarriageDrive d(DriveParameters{});
  // From top speed, braking at the current limit takes about 0.36 m with this mass.
  const double limit_m = 3.0;
  const double overtravel_m = 0.5;
  d.set_end_stops(-1.0, limit_m + overtravel_m);
  DriveTerminals t = forward(40.0);
  double peak_speed = 0.0;
  for (int i = 0; i < 100000; ++i) {  // 10 s of asking for forward torque
    t.forward_limit = d.state().position_m >= limit_m;
    d.step(kDt, t, 0.0, kMassKg);
    peak_speed = std::max(peak_speed, d.state().speed_rpm);
  }
  EXPECT_GT(peak_speed, 400.0);
  EXPECT_EQ(d.state().speed_rpm, 0.0);
  EXPECT_GE(d.state().position_m, limit_m);
  EXPECT_LT(d.state().position_m, limit_m + overtravel_m);  // stopped before the hard stop
  EXPECT_EQ(d.end_stop_hits(), 0);
  // Backing off the limit is allowed.
  DriveTerminals back = reverse(-30.0);
  back.forward_limit = true;
  run(d, back, 0.3);
  EXPECT_LT(d.state().speed_rpm, 0.0);
}

TEST(CarriageDrive, EmergencyStopBrakesToStandstillAndDropsReady) {
  CarriageDrive d(DriveParameters{});
  run(d, forward(60.0), 0.6);
  DriveTerminals t = forward(60.0);
  t.emergency_stop = true;
  EXPECT_FALSE(d.ready(t));
  run(d, t, 1.5);
  EXPECT_EQ(d.state().speed_rpm, 0.0);
  EXPECT_NEAR(d.state().armature_current_a, 0.0, 0.5);
}

TEST(CarriageDrive, BothDirectionsAtOnceAreRefusedAndCounted) {
  CarriageDrive d(DriveParameters{});
  DriveTerminals t = forward(40.0);
  t.run_reverse = true;
  run(d, t, 0.5);
  EXPECT_EQ(d.state().speed_rpm, 0.0);
  EXPECT_EQ(d.both_directions_commanded(), 1);
}

TEST(CarriageDrive, FrictionHoldsAgainstSmallTorque) {
  CarriageDrive d(DriveParameters{});
  run(d, forward(1.0), 1.0);  // 1 A gives 1.3 N m, below the 2.3 N m breakaway
  EXPECT_EQ(d.state().speed_rpm, 0.0);
}

}  // namespace

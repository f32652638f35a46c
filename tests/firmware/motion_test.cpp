// Motion as the 5 ms loop sees it (firmware/motion.hpp): the odometry and its cams, the
// speed ramp, and the braking profile, against hand calculations.
#include "firmware/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fp_traps.hpp"

namespace {

using firmware::Odometry;
using firmware::SpeedRamp;

constexpr float kK1 = 0.00098F;  // m/s per rpm
constexpr float kStandstillRpm = 3.0F;
constexpr float kHalfWidthM = 0.02F;

TEST(Odometry, IntegratesTheTachometer) {
  Odometry o;
  for (int i = 0; i < 200; ++i) {
    o.integrate(1000.0F, kK1, 0.005F);  // 0.98 m/s for a second
  }
  EXPECT_NEAR(o.position_m(), 0.98F, 1e-4F);
  o.integrate(-500.0F, kK1, 0.1F);
  EXPECT_NEAR(o.position_m(), 0.98F - 0.049F, 1e-4F);
}

TEST(Odometry, PinsItselfToTheCamEdgeItEntersBy) {
  Odometry forward;
  forward.set(2.0F);
  forward.on_cam(true, 2.35F, kHalfWidthM, 100.0F, kStandstillRpm);
  EXPECT_FLOAT_EQ(forward.position_m(), 2.35F - kHalfWidthM) << "forward: the near edge";
  Odometry reverse;
  reverse.set(2.8F);
  reverse.on_cam(true, 2.35F, kHalfWidthM, -100.0F, kStandstillRpm);
  EXPECT_FLOAT_EQ(reverse.position_m(), 2.35F + kHalfWidthM) << "reverse: the far edge";
}

TEST(Odometry, StaysInsideACamWhileOnIt) {
  Odometry o;
  o.set(0.0F);
  o.on_cam(true, 0.0F, kHalfWidthM, 50.0F, kStandstillRpm);
  o.integrate(1000.0F, kK1, 0.1F);  // 9.8 cm on: beyond the window
  o.on_cam(true, 0.0F, kHalfWidthM, 1000.0F, kStandstillRpm);
  EXPECT_FLOAT_EQ(o.position_m(), kHalfWidthM) << "clamped to the window";
  o.integrate(1000.0F, kK1, 0.1F);
  o.on_cam(false, 0.0F, kHalfWidthM, 1000.0F, kStandstillRpm);
  EXPECT_GT(o.position_m(), kHalfWidthM) << "free again off the cam";
}

TEST(Odometry, AtStandstillACamKeepsTheEstimateWithinIt) {
  Odometry o;
  o.set(0.015F);
  o.on_cam(true, 0.0F, kHalfWidthM, 0.0F, kStandstillRpm);
  EXPECT_FLOAT_EQ(o.position_m(), 0.015F) << "no edge to pin to: the estimate stands";
}

TEST(Odometry, IsDistrustedUntilACamIsMet) {
  Odometry o;
  EXPECT_TRUE(o.trusted());
  o.distrust();
  EXPECT_FALSE(o.trusted());
  o.on_cam(false, 0.0F, kHalfWidthM, -100.0F, kStandstillRpm);
  EXPECT_FALSE(o.trusted());
  o.on_cam(true, 0.0F, kHalfWidthM, -100.0F, kStandstillRpm);
  EXPECT_TRUE(o.trusted());
}

TEST(SpeedRamp, AcceleratesAndBrakesAtTheirOwnRates) {
  SpeedRamp r;
  // 100 rpm/s up, 200 rpm/s down, 0.1 s a step.
  EXPECT_FLOAT_EQ(r.step(50.0F, 100.0F, 200.0F, 0.1F), 10.0F);
  EXPECT_FLOAT_EQ(r.step(50.0F, 100.0F, 200.0F, 0.1F), 20.0F);
  EXPECT_FLOAT_EQ(r.step(0.0F, 100.0F, 200.0F, 0.1F), 0.0F) << "braking: 20 rpm in one step";
  EXPECT_FLOAT_EQ(r.step(-15.0F, 100.0F, 200.0F, 0.1F), -10.0F) << "reverse grows: accelerating";
  EXPECT_FLOAT_EQ(r.step(-15.0F, 100.0F, 200.0F, 0.1F), -15.0F) << "reaches the target exactly";
  EXPECT_FLOAT_EQ(r.step(30.0F, 100.0F, 200.0F, 0.1F), 5.0F) << "through zero: braking";
  r.set(-7.0F);
  EXPECT_FLOAT_EQ(r.value_rpm(), -7.0F);
}

TEST(ApproachSpeed, IsTheBrakingProfileToTheFinalSpeed) {
  // From v, braking a over d to v_f: v^2 = v_f^2 + 2 a d.
  const float a_m_s2 = 2.0F;
  const float brake_rpm_per_s = a_m_s2 / kK1;
  const float final_rpm = 100.0F;
  const float v_f = final_rpm * kK1;
  const float v = std::sqrt(v_f * v_f + 2.0F * a_m_s2 * 0.5F);
  EXPECT_NEAR(firmware::approach_speed_rpm(0.5F, final_rpm, brake_rpm_per_s, kK1), v / kK1, 0.01F);
  EXPECT_FLOAT_EQ(firmware::approach_speed_rpm(0.0F, final_rpm, brake_rpm_per_s, kK1), final_rpm);
  EXPECT_FLOAT_EQ(firmware::approach_speed_rpm(-1.0F, final_rpm, brake_rpm_per_s, kK1), final_rpm)
      << "past the point: the final speed";
  const saw::test::ScopedFpTrapsOff traps_off;  // a NaN compared on purpose
  EXPECT_FLOAT_EQ(firmware::approach_speed_rpm(std::nanf(""), final_rpm, brake_rpm_per_s, kK1),
                  final_rpm)
      << "a NaN distance is no distance";
}

}  // namespace

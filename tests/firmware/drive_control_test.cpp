// The carriage drive as the 5 ms loop commands it (firmware/drive_control.hpp): numbers
// in, numbers out. The backup tracked, the direction engaged only after the interlock's
// dead time, the entry cap at every tick, the prefilter on planned moves only, a drive
// released at once, a bumpless retune, and the braking ramp's feed-forward.
#include "firmware/drive_control.hpp"

#include <gtest/gtest.h>

namespace {

using firmware::Config;
using firmware::CycleOutputs;
using firmware::CycleState;
using firmware::Direction;
using firmware::DriveCommand;
using firmware::DriveControl;

const Config kConfig{};
const firmware::FastLimits kLimits = firmware::fast_limits(kConfig);

CycleOutputs forward(float target_rpm) {
  CycleOutputs out;
  out.direction = Direction::forward;
  out.target_rpm = target_rpm;
  return out;
}

DriveControl drive() {
  return DriveControl(firmware::speed_pi_config(kConfig));
}

// Steps until the interlock has engaged forward (the dead time at standstill).
void engage_forward(DriveControl& d) {
  for (int i = 0; i < 100 && d.engaged() != Direction::forward; ++i) {
    d.step(forward(0.0F), CycleState::cut, 0.0F, 0.0F, kConfig, kLimits);
  }
  ASSERT_EQ(d.engaged(), Direction::forward);
}

TEST(DriveControl, TracksTheBackupWhileItDrives) {
  DriveControl d = drive();
  CycleOutputs backup;
  backup.computer_in_control = false;
  const DriveCommand c = d.step(backup, CycleState::backup, 250.0F, 12.0F, kConfig, kLimits);
  EXPECT_FALSE(c.computer_in_control);
  EXPECT_FALSE(c.forward || c.reverse);
  EXPECT_FLOAT_EQ(c.current_a, 0.0F);
  EXPECT_FLOAT_EQ(d.reference_rpm(), 250.0F) << "the ramp sits on the measured speed";
  EXPECT_EQ(d.engaged(), Direction::forward) << "the direction of motion adopted";
  // Taking over: the PI continues from the backup's 12 A, not from zero.
  const DriveCommand first =
      d.step(forward(250.0F), CycleState::cut, 250.0F, 12.0F, kConfig, kLimits);
  EXPECT_TRUE(first.computer_in_control && first.forward);
  EXPECT_NEAR(first.current_a, 12.0F, 0.5F);
}

TEST(DriveControl, EngagesOnlyAfterTheDeadTime) {
  DriveControl d = drive();
  const DriveCommand c =
      d.step(forward(100.0F), CycleState::approach, 0.0F, 0.0F, kConfig, kLimits);
  EXPECT_TRUE(c.computer_in_control);
  EXPECT_FALSE(c.forward) << "a standstill of the dead time first";
  EXPECT_FLOAT_EQ(c.current_a, 0.0F);
  EXPECT_FLOAT_EQ(d.reference_rpm(), 0.0F) << "no reference without a direction";
  engage_forward(d);
}

TEST(DriveControl, CapsTheEntryFeedAtEveryTick) {
  DriveControl d = drive();
  engage_forward(d);
  for (int i = 0; i < 400; ++i) {
    d.step(forward(1000.0F), CycleState::entry, 100.0F, 5.0F, kConfig, kLimits);
    ASSERT_LE(d.reference_rpm(), kLimits.entry_rpm);
  }
  EXPECT_FLOAT_EQ(d.reference_rpm(), kLimits.entry_rpm);
}

// In the scanned air before an opening cut's wood, and on a faint sliver past a scanned
// entry, the cycle plans the speed itself: the cap is off.
TEST(DriveControl, LeavesTheEntryCapToTheCycleInTheAirAndOnASliver) {
  for (const bool air : {true, false}) {
    DriveControl d = drive();
    engage_forward(d);
    CycleOutputs out = forward(400.0F);
    out.in_air = air;
    out.sliver = !air;
    for (int i = 0; i < 400; ++i) {
      d.step(out, CycleState::entry, 100.0F, 5.0F, kConfig, kLimits);
    }
    EXPECT_FLOAT_EQ(d.reference_rpm(), 400.0F) << (air ? "air" : "sliver");
  }
}

TEST(DriveControl, PrefiltersPlannedMovesOnly) {
  // The same step of reference, in a cut and in the approach: the prefilter lags the
  // approach's, so its PI sees a smaller error at first.
  DriveControl cut = drive();
  DriveControl approach = drive();
  engage_forward(cut);
  engage_forward(approach);
  const DriveCommand in_cut =
      cut.step(forward(50.0F), CycleState::cut, 0.0F, 0.0F, kConfig, kLimits);
  const DriveCommand in_approach =
      approach.step(forward(50.0F), CycleState::approach, 0.0F, 0.0F, kConfig, kLimits);
  EXPECT_GT(in_cut.current_a, 0.0F);
  EXPECT_NEAR(in_approach.current_a, in_cut.current_a * kLimits.prefilter_gain, 1e-4F);
}

TEST(DriveControl, DriveOffReleasesAtOnce) {
  DriveControl d = drive();
  engage_forward(d);
  d.step(forward(300.0F), CycleState::cut, 200.0F, 10.0F, kConfig, kLimits);
  CycleOutputs off = forward(300.0F);
  off.drive_off = true;
  const DriveCommand c = d.step(off, CycleState::stopping, 200.0F, 10.0F, kConfig, kLimits);
  EXPECT_FALSE(c.forward || c.reverse) << "while still moving";
  EXPECT_FLOAT_EQ(c.current_a, 0.0F);
  EXPECT_EQ(d.engaged(), Direction::none);
}

TEST(DriveControl, ARetuneIsBumpless) {
  DriveControl d = drive();
  engage_forward(d);
  DriveCommand c{};
  for (int i = 0; i < 50; ++i) {
    c = d.step(forward(300.0F), CycleState::cut, 250.0F, 10.0F, kConfig, kLimits);
  }
  Config stiffer = kConfig;
  stiffer.speed_pi_gain_a_per_rpm = 2.0F;
  d.reconfigure(firmware::speed_pi_config(stiffer));
  const DriveCommand after =
      d.step(forward(300.0F), CycleState::cut, 300.0F, 10.0F, stiffer, kLimits);
  EXPECT_NEAR(after.current_a, c.current_a, 1.0F) << "at zero error the output stays";
}

TEST(DriveControl, ABrakingRampIsFedForwardAsCurrentAndARiseIsNot) {
  // Two drives see the same speeds; one is asked for the ramp's feed-forward at 500 rpm/s
  // per amp. Their commands differ by the ramp's slope over that, while it brakes, and
  // by nothing once the ramp stands or rises: the PI alone brings a carriage back.
  constexpr float kRpmPerSPerA = 500.0F;
  DriveControl fed = drive();
  DriveControl plain = drive();
  engage_forward(fed);
  engage_forward(plain);
  CycleOutputs out = forward(300.0F);
  out.braking = true;
  out.braking_m_s2 = 2.94F;  // 3000 rpm/s at 0.98 mm per turn, over the configured 2.5
  const auto both = [&](float speed_rpm) {
    CycleOutputs with = out;
    with.feed_forward_rpm_per_s_per_a = kRpmPerSPerA;
    const DriveCommand a = fed.step(with, CycleState::cut, speed_rpm, 0.0F, kConfig, kLimits);
    const DriveCommand b = plain.step(out, CycleState::cut, speed_rpm, 0.0F, kConfig, kLimits);
    return a.current_a - b.current_a;
  };
  for (int i = 0; i < 200; ++i) {
    EXPECT_NEAR(both(fed.reference_rpm()), 0.0F, 1e-3F) << "rising to 300 rpm";
  }
  out.target_rpm = 100.0F;
  const float slope_rpm_s = -2.94F / kConfig.feed_per_rpm_m_s;
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(both(fed.reference_rpm()), slope_rpm_s / kRpmPerSPerA, 0.01F)
        << "braking, tick " << i;
  }
  for (int i = 0; i < 40; ++i) {
    both(fed.reference_rpm());
  }
  ASSERT_FLOAT_EQ(fed.reference_rpm(), 100.0F);
  EXPECT_NEAR(both(100.0F), 0.0F, 1e-3F) << "the ramp stands: no feed-forward left";
}

TEST(DriveControl, ReportsThePiAtItsLimit) {
  DriveControl d = drive();
  engage_forward(d);
  DriveCommand c{};
  for (int i = 0; i < 20; ++i) {
    c = d.step(forward(1500.0F), CycleState::cut, 0.0F, 0.0F, kConfig, kLimits);
  }
  EXPECT_FLOAT_EQ(c.current_a, kConfig.armature_current_limit_a);
  EXPECT_TRUE(c.pi_at_limit);
}

}  // namespace

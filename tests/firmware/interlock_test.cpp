// The direction interlock (firmware/interlock.hpp) rule by rule: forward and reverse never
// together; a direction is engaged only after a standstill of the dead time, released
// only after one, and the next engaged only a dead time after the release; a take-over
// adopts the direction of motion. The times are binary fractions (a 0.25 s step, a 1 s
// dead time), so every boundary falls exactly on a step. At the end, the same rules at
// the carriage's outputs on the virtual sawmill, at the reversal after a cut.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "board/sim/sim_board.hpp"
#include "firmware/interlock.hpp"
#include "sim_firmware.hpp"

namespace {

using firmware::Direction;
using firmware::DirectionInterlock;

constexpr float kStandstillRpm = 3.0F;
constexpr float kDeadTimeS = 1.0F;
constexpr float kStepS = 0.25F;
constexpr int kStepsPerDeadTime = 4;

class Interlock : public testing::Test {
 protected:
  Direction step(Direction wanted, float speed_rpm) {
    const auto out = interlock_.update(wanted, speed_rpm, kStandstillRpm, kDeadTimeS, kStepS);
    EXPECT_FALSE(out.forward && out.reverse);
    EXPECT_EQ(out.forward, interlock_.engaged() == Direction::forward);
    EXPECT_EQ(out.reverse, interlock_.engaged() == Direction::reverse);
    return interlock_.engaged();
  }
  // `n` steps of `wanted` at `speed_rpm`; the direction engaged after each.
  std::vector<Direction> steps(int n, Direction wanted, float speed_rpm) {
    std::vector<Direction> engaged;
    for (int i = 0; i < n; ++i) {
      engaged.push_back(step(wanted, speed_rpm));
    }
    return engaged;
  }
  // Engaged in `d` from a fresh interlock, and under way.
  void engage(Direction d) {
    steps(kStepsPerDeadTime, d, 0.0F);
    step(d, d == Direction::forward ? 500.0F : -500.0F);
    ASSERT_EQ(interlock_.engaged(), d);
  }

  DirectionInterlock interlock_;
};

using Engaged = std::vector<Direction>;
constexpr Direction kNone = Direction::none;
constexpr Direction kFwd = Direction::forward;
constexpr Direction kRev = Direction::reverse;

TEST_F(Interlock, StartsWithNothingEngaged) {
  EXPECT_EQ(interlock_.engaged(), kNone);
  EXPECT_EQ(step(kNone, 0.0F), kNone);
}

TEST_F(Interlock, EngagesOnlyAfterAStandstillOfTheDeadTime) {
  EXPECT_EQ(steps(4, kFwd, 0.0F), (Engaged{kNone, kNone, kNone, kFwd}));
  EXPECT_EQ(steps(3, kFwd, 500.0F), (Engaged{kFwd, kFwd, kFwd}));  // engaged, it stays
}

TEST_F(Interlock, EngagesReverseTheSameWay) {
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kNone, kNone, kNone, kRev}));
}

TEST_F(Interlock, TheStandstillThresholdItselfIsMotion) {
  // |n| < standstill_rpm is standstill; at the threshold, either way, the carriage moves.
  EXPECT_EQ(steps(8, kFwd, kStandstillRpm), Engaged(8, kNone));
  EXPECT_EQ(steps(8, kFwd, -kStandstillRpm), Engaged(8, kNone));
  EXPECT_EQ(steps(4, kFwd, -0.99F * kStandstillRpm), (Engaged{kNone, kNone, kNone, kFwd}));
}

TEST_F(Interlock, AnyMotionRestartsTheStandstillTime) {
  // Three steps still, one moving, three still: never a whole dead time at rest.
  for (int round = 0; round < 3; ++round) {
    EXPECT_EQ(steps(3, kFwd, 0.0F), Engaged(3, kNone));
    EXPECT_EQ(step(kFwd, 10.0F), kNone);
  }
  EXPECT_EQ(steps(4, kFwd, 0.0F), (Engaged{kNone, kNone, kNone, kFwd}));
}

TEST_F(Interlock, AChangeOfDirectionWaitsForStandstillAndASecondDeadTime) {
  engage(kFwd);
  // Reverse wanted while still moving forward: forward stays engaged (the carriage
  // brakes with it) for as long as it moves.
  EXPECT_EQ(steps(10, kRev, 400.0F), Engaged(10, kFwd));
  // At standstill: released after the dead time ...
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kFwd, kFwd, kFwd, kNone}));
  // ... and reverse engaged a dead time after the release.
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kNone, kNone, kNone, kRev}));
}

TEST_F(Interlock, MotionBetweenTheReleaseAndTheNewDirectionHoldsItOff) {
  engage(kFwd);
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kFwd, kFwd, kFwd, kNone}));
  // The carriage drifts after the release: the new direction waits for standstill again.
  EXPECT_EQ(steps(2, kRev, -20.0F), Engaged(2, kNone));
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kNone, kNone, kNone, kRev}));
}

TEST_F(Interlock, AReleaseNeedsAStandstillOfTheWholeDeadTime) {
  engage(kRev);
  for (int round = 0; round < 3; ++round) {
    EXPECT_EQ(steps(3, kNone, 0.0F), Engaged(3, kRev));
    EXPECT_EQ(step(kNone, -50.0F), kRev);
  }
  EXPECT_EQ(steps(4, kNone, 0.0F), (Engaged{kRev, kRev, kRev, kNone}));
  // Nothing wanted, nothing engaged, however long.
  EXPECT_EQ(steps(8, kNone, 0.0F), Engaged(8, kNone));
}

TEST_F(Interlock, TheSameDirectionAgainAfterAReleaseAlsoWaitsTheDeadTime) {
  engage(kFwd);
  EXPECT_EQ(steps(4, kNone, 0.0F), (Engaged{kFwd, kFwd, kFwd, kNone}));
  EXPECT_EQ(steps(4, kFwd, 0.0F), (Engaged{kNone, kNone, kNone, kFwd}));
}

TEST_F(Interlock, AnImmediateReleaseDropsTheDirectionAtOnce) {
  engage(kFwd);
  EXPECT_EQ(steps(2, kFwd, 600.0F), Engaged(2, kFwd));
  interlock_.release();
  EXPECT_EQ(interlock_.engaged(), kNone);
  // While the carriage coasts nothing is engaged, whatever is wanted; at rest again,
  // after the dead time, it may be.
  EXPECT_EQ(steps(6, kFwd, 300.0F), Engaged(6, kNone));
  EXPECT_EQ(steps(4, kFwd, 0.0F), (Engaged{kNone, kNone, kNone, kFwd}));
}

TEST_F(Interlock, ATakeOverAdoptsTheDirectionOfMotion) {
  interlock_.adopt(kStandstillRpm, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kFwd);
  interlock_.adopt(0.99F * kStandstillRpm, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kNone);
  interlock_.adopt(-kStandstillRpm, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kRev);
  interlock_.adopt(-0.99F * kStandstillRpm, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kNone);
  interlock_.adopt(1200.0F, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kFwd);
  interlock_.adopt(-800.0F, kStandstillRpm);
  EXPECT_EQ(interlock_.engaged(), kRev);
}

TEST_F(Interlock, AfterATakeOverInMotionTheComputersChangeOfDirectionWaitsAsAnyOther) {
  interlock_.adopt(500.0F, kStandstillRpm);
  // The computer wants reverse: forward stays until a standstill of the dead time, then
  // reverse follows a dead time after the release.
  EXPECT_EQ(steps(5, kRev, 500.0F), Engaged(5, kFwd));
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kFwd, kFwd, kFwd, kNone}));
  EXPECT_EQ(steps(4, kRev, 0.0F), (Engaged{kNone, kNone, kNone, kRev}));
}

TEST_F(Interlock, ATakeOverAtRestStartsTheDeadTimeAfresh) {
  // A long standstill before the take-over does not count: the backup may have had any
  // direction engaged in it.
  steps(20, kNone, 0.0F);
  interlock_.adopt(0.0F, kStandstillRpm);
  EXPECT_EQ(steps(4, kFwd, 0.0F), (Engaged{kNone, kNone, kNone, kFwd}));
}

TEST(InterlockRandom, NoSequenceEngagesAgainstTheRules) {
  // Random wants and speeds, with the rules checked against a model kept here: a change
  // of the engaged direction is none -> d or d -> none; d -> none only after a standstill
  // of at least the dead time; none -> d only after a standstill and a release (or the
  // start) at least a dead time ago.
  DirectionInterlock interlock;
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> want(0, 2);
  std::uniform_int_distribution<int> moving(0, 9);
  float still_s = 0.0F;  // binary fractions: exact in float as in the interlock
  float since_release_s = 0.0F;
  Direction engaged = Direction::none;
  int engagements = 0;
  int releases = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto wanted = static_cast<Direction>(want(rng));
    const float speed = moving(rng) == 0 ? 100.0F : 0.0F;
    still_s = speed == 0.0F ? still_s + kStepS : 0.0F;
    since_release_s += kStepS;
    const auto out = interlock.update(wanted, speed, kStandstillRpm, kDeadTimeS, kStepS);
    ASSERT_FALSE(out.forward && out.reverse);
    const Direction now = interlock.engaged();
    if (now != engaged) {
      if (now == Direction::none) {
        ASSERT_GE(still_s, kDeadTimeS) << "released in motion at step " << i;
        since_release_s = 0.0F;
        ++releases;
      } else {
        ASSERT_EQ(engaged, Direction::none) << "reversed without a release at step " << i;
        ASSERT_EQ(now, wanted);
        ASSERT_GE(still_s, kDeadTimeS) << "engaged in motion at step " << i;
        ASSERT_GE(since_release_s, kDeadTimeS) << "engaged too soon at step " << i;
        ++engagements;
      }
    } else if (now != wanted) {
      // Held against the wish only while the rules forbid the change.
      const bool may_release = now != Direction::none && still_s >= kDeadTimeS;
      const bool may_engage =
          now == Direction::none && still_s >= kDeadTimeS && since_release_s >= kDeadTimeS;
      ASSERT_FALSE(may_release || may_engage) << "held without reason at step " << i;
    }
    engaged = now;
  }
  EXPECT_GT(engagements, 1000);
  EXPECT_GT(releases, 1000);
}

// --- at the carriage's outputs ------------------------------------------------------------

TEST(InterlockOnTheSaw, TheReversalAfterTheCutWaitsForStandstillAndTwoDeadTimes) {
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.ready_to_start();
  ASSERT_EQ(sim.command("START"), "OK");
  ASSERT_TRUE(sim.run_until([&] { return sim.state() == firmware::CycleState::tail_stop; }, 60.0));
  const double dead_time_s = static_cast<double>(firmware::Config{}.direction_dead_time_s);
  const double standstill_rpm = static_cast<double>(firmware::Config{}.standstill_rpm);
  // Every millisecond through the tail stop and into the return.
  double forward_off_s = -1.0;
  double reverse_on_s = -1.0;
  double still_since_s = -1.0;
  bool both = false;
  sim.on_step([&] {
    const auto c = sim.board().outputs();
    const auto& t = sim.plant().truth();
    both = both || (c.drive_forward && c.drive_reverse);
    if (std::abs(t.speed_rpm) >= standstill_rpm) {
      still_since_s = -1.0;
    } else if (still_since_s < 0.0) {
      still_since_s = t.time_s;
    }
    if (!c.drive_forward && forward_off_s < 0.0) {
      forward_off_s = t.time_s;
      // The release finds the carriage at rest, and at rest for the dead time.
      EXPECT_GE(still_since_s, 0.0);
      EXPECT_GE(t.time_s - still_since_s, dead_time_s - 0.006);
    }
    if (c.drive_reverse && reverse_on_s < 0.0) {
      reverse_on_s = t.time_s;
    }
  });
  ASSERT_TRUE(sim.run_until([&] { return reverse_on_s >= 0.0; }, 20.0));
  EXPECT_FALSE(both);
  ASSERT_GE(forward_off_s, 0.0);
  EXPECT_GE(reverse_on_s - forward_off_s, dead_time_s - 0.006);
  EXPECT_LE(reverse_on_s - forward_off_s, dead_time_s + 0.011);
  EXPECT_EQ(sim.state(), firmware::CycleState::return_to_entry);
}

}  // namespace

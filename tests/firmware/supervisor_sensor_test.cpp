// The supervisor's sensor rules (firmware/src/supervisor.hpp) on the virtual sawmill: the
// saw current and the tachometer, each detection path on its own (the others held off),
// its boundary (what is not yet a fault) and the screen that keeps a bad sample from the
// loops. faults_test.cpp measures the reactions against their latency budgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "board/sim/sim_board.hpp"
#include "control/numeric.hpp"
#include "supervisor_fixture.hpp"

namespace saw::test {
namespace {

// --- the saw current sensor ------------------------------------------------------------

TEST_F(Supervisor, SawSensorShortedToFullScaleHandsOverToTheBackup) {
  run_to(CycleState::cut);
  sim_.board().saw_current_fake().set_fault([](double) { return 1000.0; });  // 4095 counts
  const int took = ms_until([&] { return !computer_selected(); }, 500);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, 3 * kPeriodMs + budget_ms(Fault::saw_current_sensor));
  EXPECT_TRUE(latched(Fault::saw_current_sensor));
  // Still shorted: the cause is present at rest too, so a reset keeps it.
  EXPECT_NE(sim_.command("RESET").find("saw_current_sensor"), std::string::npos);
  sim_.board().saw_current_fake().clear_fault();
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET").find("saw_current_sensor"), std::string::npos);
  EXPECT_FALSE(latched(Fault::saw_current_sensor));
}

// A channel at a rail: the saw current open (0 A, the unipolar input's bottom), the
// tachometer past full scale.
struct RailedChannel {
  const char* name;
  board::sim::SimAnalogInput& (board::sim::SimBoard::*fake)();
  double rail;  // in the channel's physical unit, before the converter
  Fault fault;
};

class SamplesAtTheRail : public SupervisorFixture<testing::TestWithParam<RailedChannel>> {};

TEST_P(SamplesAtTheRail, TwoAreAGlitchAndThreeAFault) {
  auto& input = (sim_.board().*GetParam().fake)();
  const double rail = GetParam().rail;
  run_ticks(1);
  input.set_fault([rail](double) { return rail; });
  run_ticks(2);
  input.clear_fault();
  sim_.run_for_ms(100);
  EXPECT_FALSE(any_fault());
  input.set_fault([rail](double) { return rail; });
  run_ticks(3);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(GetParam().fault));
}

INSTANTIATE_TEST_SUITE_P(
    Channels, SamplesAtTheRail,
    testing::Values(RailedChannel{"saw_current", &board::sim::SimBoard::saw_current_fake, 0.0,
                                  Fault::saw_current_sensor},
                    RailedChannel{"tachometer", &board::sim::SimBoard::tachometer_fake, 5000.0,
                                  Fault::tachometer}),
    [](const testing::TestParamInfo<RailedChannel>& p) { return std::string(p.param.name); });

TEST_F(Supervisor, SawCurrentJustAboveHalfTheNoLoadCurrentIsPlausible) {
  // The rule is a reading below I0 / 2 for 0.2 s; at rest the saw turns at I0 = 18 A.
  const double no_load_a = static_cast<double>(firmware::Config{}.no_load_current_a);
  auto& saw = sim_.board().saw_current_fake();
  saw.set_fault([no_load_a](double) { return 0.55 * no_load_a; });
  sim_.run_for_ms(1000);
  EXPECT_FALSE(any_fault());
  saw.set_fault([no_load_a](double) { return 0.45 * no_load_a; });
  const int took = ms_until([&] { return latched(Fault::saw_current_sensor); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, 200.0 - kPeriodMs);
  EXPECT_LE(took, 200.0 + kPeriodMs);
}

TEST_F(Supervisor, AFrozenSawReadingOutsideTheCutIsNotAFault) {
  // In the approach the feed rises from standstill to 40 m/min, over more than the
  // stuck time, with the reading frozen: only a loaded saw must move its reading.
  const double frozen = sim_.plant().measured(plant_sim::AnalogSignal::saw_current);
  sim_.board().saw_current_fake().set_fault([frozen](double) { return frozen; });
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.state() == CycleState::entry; }, 10.0));
  EXPECT_FALSE(any_fault());
  EXPECT_GT(sim_.plant().truth().time_s, ms(firmware::Config{}.sensor_stuck_time_s) / 1000.0);
}

TEST_F(Supervisor, ASawReadingFrozenThroughTheCutIsFoundAfterTheStuckTime) {
  // Monitor only: a fixed feed, where the loop itself would never move the reading.
  ASSERT_EQ(set("sensor_stuck_time_s", "1").rfind("OK", 0), 0U);
  ASSERT_EQ(sim_.command("MONITOR ON").rfind("OK", 0), 0U);
  run_to(CycleState::cut);
  auto& saw = sim_.board().saw_current_fake();
  const double frozen = sim_.plant().measured(plant_sim::AnalogSignal::saw_current);
  saw.set_fault([frozen](double) { return frozen; });
  sim_.run_for_ms(900);
  // One sample a few counts off: the reading is alive, and the stuck time starts again.
  saw.set_fault([frozen](double) { return frozen + 0.1; });
  run_ticks(1);
  saw.set_fault([frozen](double) { return frozen; });
  sim_.run_for_ms(900);
  ASSERT_EQ(sim_.state(), CycleState::cut);
  EXPECT_FALSE(any_fault());
  const int took = ms_until([&] { return latched(Fault::saw_current_sensor); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, 100 - 2 * kPeriodMs);
  EXPECT_LE(took, 100 + kPeriodMs);
  sim_.run_for_ms(static_cast<int>(budget_ms(Fault::saw_current_sensor)));
  EXPECT_FALSE(computer_selected());
}

// --- the tachometer --------------------------------------------------------------------

TEST_F(Supervisor, TachometerShortedToTheNegativeRailIsCaughtInThreePeriods) {
  run_to(CycleState::return_to_entry);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm < -100.0; }, 5.0));
  sim_.board().tachometer_fake().set_fault([](double) { return -5000.0; });  // 0 counts
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 200);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, 3 * kPeriodMs + budget_ms(Fault::tachometer));
  sim_.run_for_ms(10);
  EXPECT_TRUE(drive_released());
  EXPECT_NE(sim_.command("RESET").find("tachometer"), std::string::npos);  // still shorted
  sim_.board().tachometer_fake().clear_fault();
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET").find("tachometer"), std::string::npos);
  EXPECT_FALSE(latched(Fault::tachometer));
}

TEST_F(Supervisor, ATachometerFrozenAtSpeedIsFoundByTheChargeTheDrivePushes) {
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm > 200.0; }, 5.0));
  // Frozen at 200-odd rpm while the carriage speeds up: far from standstill (the lost
  // rule cannot see it) and the right way (nor the direction rule). The speed PI pushes
  // its full current against the reading that does not move.
  const double frozen = tach_reading();
  sim_.board().tachometer_fake().set_fault([frozen](double) { return frozen; });
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, ms(firmware::Config{}.tach_lost_time_s) + budget_ms(Fault::tachometer));
  EXPECT_GT(sim_.plant().truth().speed_rpm, 100.0);
  sim_.run_for_ms(10);
  EXPECT_TRUE(drive_released());
  // Only motion under the drive shows it, and the drive is off now: a reset clears it.
  sim_.run_for_ms(500);
  EXPECT_EQ(sim_.command("RESET"), "OK");
  EXPECT_FALSE(latched(Fault::tachometer));
}

TEST_F(Supervisor, ANoisyStandstillReadingUnderFullCurrentIsALostTachometer) {
  // Lost before the start: it reads standstill, never the same count twice running (the
  // frozen rule resets) and never a leap (it reads what it read at rest). The approach
  // starts and the PI drives its full current: the lost rule, after tach_lost_time_s.
  int reads = 0;
  sim_.board().tachometer_fake().set_fault(
      [reads](double) mutable { return (++reads % 2 == 0) ? 0.0 : 1.5; });
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().armature_current_a > 45.0; }, 5.0));
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 2000);
  ASSERT_GE(took, 0);
  const double lost_ms = ms(firmware::Config{}.tach_lost_time_s);
  EXPECT_GE(took, lost_ms - 4 * kPeriodMs);
  EXPECT_LE(took, lost_ms + budget_ms(Fault::tachometer));
  EXPECT_GT(sim_.plant().truth().speed_rpm, 100.0);  // it did move
}

TEST_F(Supervisor, ATachometerRunningAgainstTheReverseDirectionDropsTheDrive) {
  run_to(CycleState::return_to_entry);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm < -300.0; }, 5.0));
  // Reverse engaged, and the reading swings over to forward, 40 rpm a sample (no leap):
  // a tachometer whose polarity fails.
  double reading = tach_reading();
  sim_.board().tachometer_fake().set_fault([reading](double rpm) mutable {
    reading += control::clamp(-rpm - reading, -40.0, 40.0);
    return reading;
  });
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, 100.0);  // the swing, then 0.1 s the wrong way
  EXPECT_LE(took, 200.0 + 100.0 + budget_ms(Fault::tachometer));
  sim_.run_for_ms(10);
  EXPECT_TRUE(drive_released());
}

TEST_F(Supervisor, ATachometerRunningAgainstTheForwardDirectionDropsTheDrive) {
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm > 300.0; }, 5.0));
  double reading = tach_reading();
  sim_.board().tachometer_fake().set_fault([reading](double rpm) mutable {
    reading += control::clamp(-rpm - reading, -40.0, 40.0);
    return reading;
  });
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, 100.0);
  EXPECT_LE(took, 200.0 + 100.0 + budget_ms(Fault::tachometer));
  sim_.run_for_ms(10);
  EXPECT_TRUE(drive_released());
}

TEST_F(Supervisor, ATachometerSpikeOfTwoSamplesIsScreenedFromTheDrive) {
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm > 600.0; }, 10.0));
  sim_.run_for_ms(200);
  run_ticks(1);
  // Two samples 500 rpm off: the speed PI keeps the last good sample, so the current
  // reference does not kick (unscreened, the PI's 1 A/rpm would send it to its limit).
  const double before_a = sim_.board().outputs().current_reference_a;
  double worst_a = 0.0;
  sim_.on_step([&] {
    worst_a = std::max(worst_a, std::abs(sim_.board().outputs().current_reference_a - before_a));
  });
  sim_.board().tachometer_fake().set_fault([](double rpm) { return rpm + 500.0; });
  run_ticks(2);
  sim_.board().tachometer_fake().clear_fault();
  sim_.run_for_ms(50);
  sim_.on_step(nullptr);
  EXPECT_LT(worst_a, 15.0);
  sim_.run_for_ms(200);
  EXPECT_FALSE(any_fault());
}

TEST_F(Supervisor, ThreeTachometerLeapsInARowAreAFault) {
  run_to(CycleState::approach);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm > 600.0; }, 10.0));
  run_ticks(1);
  sim_.board().tachometer_fake().set_fault([](double rpm) { return rpm - 300.0; });
  run_ticks(2);
  sim_.run_for_ms(1);
  EXPECT_FALSE(latched(Fault::tachometer));
  run_ticks(1);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(Fault::tachometer));
  sim_.run_for_ms(10);
  EXPECT_TRUE(drive_released());
}

class NearFullScale : public SupervisorFixture<testing::TestWithParam<double>> {};

TEST_P(NearFullScale, TheRailIsScreenedFromTheLoopsWithoutCountingAsALeap) {
  // At rest, a reading that drifts out to full scale (+-2000 rpm) in steps a carriage
  // could make, touches the rail twice, spikes once and drifts back. The rail samples
  // are no leaps from there, but they are never used: the speed the loops run on (and
  // report) never shows full scale. With the spike after them screened like a first leap,
  // nothing is a fault; a third sample at the rail is one.
  const double sign = GetParam();
  const auto drift = [sign](int rail_samples) {
    std::vector<double> script;
    for (int step = 1; step * 40 < 1980; ++step) {
      script.push_back(sign * 40.0 * step);
    }
    script.push_back(sign * 1980.0);
    for (int i = 0; i < rail_samples; ++i) {
      script.push_back(sign * 2100.0);  // beyond full scale: the converter's end count
    }
    script.push_back(sign * 1000.0);  // a spike
    for (int step = 0; 1980 - step * 40 > 0; ++step) {
      script.push_back(sign * (1980.0 - 40.0 * step));
    }
    return script;
  };
  for (const int rail_samples : {2, 3}) {
    const auto script = std::make_shared<std::vector<double>>(drift(rail_samples));
    auto next = std::make_shared<std::size_t>(0);
    run_ticks(1);
    sim_.board().tachometer_fake().set_fault(
        [script, next](double rpm) { return *next < script->size() ? (*script)[(*next)++] : rpm; });
    double widest_rpm = 0.0;
    sim_.on_step([&] {
      widest_rpm =
          std::max(widest_rpm, std::abs(static_cast<double>(sim_.firmware().status().speed_rpm)));
    });
    run_ticks(script->size() + 2);
    sim_.on_step(nullptr);
    sim_.board().tachometer_fake().clear_fault();
    sim_.run_for_ms(20);
    EXPECT_EQ(latched(Fault::tachometer), rail_samples == 3) << rail_samples << " at the rail";
    EXPECT_GE(widest_rpm, 1970.0);  // the drift itself is used ...
    EXPECT_LT(widest_rpm, 1990.0);  // ... the rail (2000 rpm) never
    EXPECT_EQ(sim_.command("RESET"), "OK");
  }
}

INSTANTIATE_TEST_SUITE_P(Sides, NearFullScale, testing::Values(1.0, -1.0),
                         [](const testing::TestParamInfo<double>& p) {
                           return std::string(p.param > 0.0 ? "forward" : "reverse");
                         });

TEST_F(Supervisor, ATachometerFrozenInTheEntryIsFoundWithinTwoRippleCycles) {
  run_to(CycleState::entry);
  const double entry_m_min = static_cast<double>(firmware::Config{}.entry_feed_m_min);
  ASSERT_TRUE(
      sim_.run_until([&] { return sim_.plant().truth().feed_m_min > 0.95 * entry_m_min; }, 10.0));
  sim_.run_for_ms(100);
  // At the entry feed the drive pushes little: the charge rule would take long. The
  // reading of a live tachometer moves within 1.5 ripple cycles (16 a turn) at the
  // slowest the check admits, 0.8 of the entry feed.
  const double frozen = tach_reading();
  sim_.board().tachometer_fake().set_fault([frozen](double) { return frozen; });
  const double entry_rpm =
      entry_m_min / 60.0 / static_cast<double>(firmware::Config{}.feed_per_rpm_m_s);
  const double still_ms = std::max(
      40.0, 1.5 * 60000.0 / (16.0 * static_cast<double>(firmware::kStillShareOfEntry) * entry_rpm));
  const int took = ms_until([&] { return latched(Fault::tachometer); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, still_ms - 2 * kPeriodMs);
  EXPECT_LE(took, still_ms + budget_ms(Fault::tachometer));
}

TEST_F(Supervisor, ALiveReadingStandingStillAtAnAliasedSpeedOutsideTheEntryIsNoFault) {
  // At 750 rpm the commutator ripple (16 a turn, 200 Hz) aliases to DC at the 5 ms
  // sampling: a live reading may stand on one count for many samples. Only the entry's
  // low feed is judged by the count alone.
  ASSERT_EQ(set("approach_feed_m_min", "44.1").rfind("OK", 0), 0U);  // 750 rpm
  run_to(CycleState::approach);
  int run = 0;
  int longest = 0;
  hal::Counts last = 0;
  auto& tach = sim_.board().tachometer();
  sim_.on_step([&] {
    const hal::Counts now = tach.read().value;
    run = now == last ? run + 1 : 0;
    longest = std::max(longest, run);
    last = now;
  });
  ASSERT_TRUE(sim_.run_until([&] { return sim_.state() == CycleState::entry; }, 20.0));
  sim_.on_step(nullptr);
  EXPECT_GT(longest, 100);  // ms on one count: long past the entry rule's 45 ms
  EXPECT_FALSE(any_fault());
}

TEST_F(Supervisor, AReadingStillAtTheStartOfANextEntryIsNoFault) {
  // The entry of the next board starts from standstill at the entry cam: the reading
  // stands still (no ripple at rest) until the carriage moves, which is no fault.
  run_to(CycleState::set_next_board);
  ASSERT_EQ(sim_.command("NEXT"), "OK");
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().cut_position_m > 0.05; }, 20.0));
  EXPECT_FALSE(any_fault());
}

TEST_F(Supervisor, TheArmatureCurrentAtARailIsItsOwnFaultAndNotTheTachometers) {
  // At rest, the tachometer reads standstill to the count. A DC current input at its
  // rail would look like full current against a frozen, lost tachometer: the rules that
  // judge the tachometer by that current stand down while it is at a rail.
  auto& armature = sim_.board().armature_current_fake();
  for (const double rail_a : {1000.0, -1000.0}) {
    run_ticks(1);
    armature.set_fault([rail_a](double) { return rail_a; });
    run_ticks(2);
    armature.clear_fault();
    sim_.run_for_ms(50);
    EXPECT_FALSE(any_fault());  // two samples: a glitch
    armature.set_fault([rail_a](double) { return rail_a; });
    run_ticks(3);
    sim_.run_for_ms(1);
    EXPECT_TRUE(latched(Fault::armature_current_sensor));
    sim_.run_for_ms(500);
    EXPECT_FALSE(latched(Fault::tachometer));
    EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: armature_current_sensor");
    armature.clear_fault();
    sim_.run_for_ms(20);
    EXPECT_EQ(sim_.command("RESET"), "OK");
    EXPECT_FALSE(any_fault());
  }
}

TEST_F(Supervisor, TheBackupDrivingAgainstAStuckTachometerIsNotJudgedByTheComputer) {
  run_to(CycleState::backup);
  // The tachometer reads standstill, frozen, while the backup's own regulator pushes the
  // carriage up to speed at full current: the computer does not drive, so neither the
  // frozen nor the lost rule applies.
  sim_.board().tachometer_fake().set_fault([](double) { return 0.0; });
  sim_.plant().console().backup_direction = 1;
  sim_.plant().console().backup_speed_rpm = 1400.0;
  sim_.run_for_ms(700);
  EXPECT_GT(sim_.plant().truth().speed_rpm, 1000.0);
  sim_.plant().console().backup_direction = 0;
  sim_.run_for_ms(300);
  EXPECT_FALSE(latched(Fault::tachometer));
}

}  // namespace
}  // namespace saw::test

// The supervisor (firmware/src/supervisor.hpp) rule by rule, on the virtual sawmill: each
// detection path of each fault on its own (the others held off), its boundary (what is
// not yet a fault), the causes an operator reset tests, and the deadline rules to the
// tick. faults_test.cpp measures the reactions against their latency budgets; this file
// pins down what the rules themselves decide. At the end, the FaultSet and Debounce the
// rules are built on (firmware/faults.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/simulated_saw.hpp"
#include "board/sim/sim_board.hpp"
#include "control/numeric.hpp"
#include "firmware/faults.hpp"
#include "firmware/firmware.hpp"
#include "sim_firmware.hpp"

namespace {

using firmware::CycleState;
using firmware::Fault;
using firmware::Reaction;

constexpr double kPeriodMs = 5.0;

double ms(float seconds) {
  return static_cast<double>(seconds) * 1000.0;
}

template <typename Base>
class SupervisorFixture : public Base {
 protected:
  void SetUp() override { sim_.ready_to_start(); }

  // Drives the cycle into `state` as an operator would (faults_test.cpp does the same):
  // START and wait (the cut a metre into the log), HOLD in the cut, DONE at the entry for
  // the return to loading, STOP in the approach, BACKUP for the backup.
  void run_to(CycleState state) {
    if (state == CycleState::idle) {
      return;
    }
    if (state == CycleState::backup) {
      ASSERT_EQ(sim_.command("BACKUP"), "OK");
      wait_for(state);
      return;
    }
    ASSERT_EQ(sim_.command("START"), "OK");
    switch (state) {
      case CycleState::return_to_loading:
        wait_for(CycleState::set_next_board);
        ASSERT_EQ(sim_.command("DONE"), "OK");
        break;
      case CycleState::hold:
        wait_for(CycleState::cut);
        ASSERT_EQ(sim_.command("HOLD"), "OK");
        break;
      case CycleState::stopped:
        wait_for(CycleState::approach);
        ASSERT_EQ(sim_.command("STOP"), "OK");
        break;
      default:
        break;
    }
    wait_for(state);
  }
  void wait_for(CycleState s) {
    ASSERT_TRUE(sim_.run_until(
        [&] {
          return sim_.state() == s &&
                 (s != CycleState::cut || sim_.plant().truth().cut_position_m > 1.0);
        },
        60.0))
        << "never reached " << firmware::name(s) << ", in " << firmware::name(sim_.state());
  }

  bool latched(Fault f) const { return (sim_.firmware().status().faults & firmware::bit(f)) != 0U; }
  bool any_fault() const { return sim_.firmware().status().faults != 0U; }
  bool computer_selected() const { return sim_.board().plant_commands().computer_selected; }
  bool drive_released() const {
    const auto c = sim_.board().plant_commands();
    return !c.drive_forward && !c.drive_reverse;
  }
  // Milliseconds until `reaction` holds, at most `limit_ms`; -1 if it never does.
  int ms_until(const std::function<bool()>& reaction, int limit_ms) {
    for (int t = 0; t <= limit_ms; ++t) {
      if (reaction()) {
        return t;
      }
      sim_.run_for_ms(1);
    }
    return -1;
  }
  static double budget_ms(Fault f) {
    return firmware::info(f).latency_periods * kPeriodMs + kPeriodMs;
  }

  std::uint64_t speed_ticks() { return sim_.board().speed_loop_timer().fired(); }
  // Runs until `n` more 5 ms ticks have run (the fakes are read once per tick).
  void run_ticks(std::uint64_t n) {
    const std::uint64_t until = speed_ticks() + n;
    while (speed_ticks() < until) {
      sim_.run_for_ms(1);
    }
  }
  // Runs to just after a 40 ms tick, which runs just after the 5 ms tick due with it.
  void run_to_load_tick() {
    const std::uint64_t fired = sim_.board().load_loop_timer().fired();
    while (sim_.board().load_loop_timer().fired() == fired) {
      sim_.run_for_ms(1);
    }
  }
  void start_speed_timer() {
    ASSERT_EQ(
        sim_.board().speed_loop_timer().start(
            firmware::kSpeedPeriod,
            {[](void* f) { static_cast<firmware::Firmware*>(f)->speed_tick(); }, &sim_.firmware()}),
        hal::Status::ok);
  }
  void start_load_timer() {
    ASSERT_EQ(
        sim_.board().load_loop_timer().start(
            firmware::kLoadPeriod,
            {[](void* f) { static_cast<firmware::Firmware*>(f)->load_tick(); }, &sim_.firmware()}),
        hal::Status::ok);
  }
  // Both loops held off for `gap_ms` after a coinciding pair of ticks, then restarted
  // together, in phase: the next 5 ms tick comes gap_ms + 5 ms after the last, and every
  // 40 ms tick still finds exactly one new window.
  void shift_both_loops(hal::Duration gap) {
    run_to_load_tick();
    sim_.board().speed_loop_timer().stop();
    sim_.board().load_loop_timer().stop();
    sim_.board().advance(gap);
    start_speed_timer();
    start_load_timer();
  }
  // An empty line every 50 ms: the remote host's link stays alive without replies.
  void keep_link_alive(bool alive) {
    if (!alive) {
      sim_.on_step(nullptr);
      return;
    }
    auto since_ms = std::make_shared<int>(0);
    sim_.on_step([this, since_ms] {
      if (++*since_ms >= 50) {
        *since_ms = 0;
        sim_.inject({'\n'});
      }
    });
  }
  std::string set(const std::string& name, const std::string& value) {
    return sim_.command("SET " + name + " " + value);
  }
  double tach_reading() { return sim_.plant().measured(plant_sim::AnalogSignal::tachometer); }

  saw::test::SimFirmware sim_{saw::test::paper_scenario()};
};

using Supervisor = SupervisorFixture<testing::Test>;

std::string state_name(const testing::TestParamInfo<CycleState>& param_info) {
  return firmware::name(param_info.param);
}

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

TEST_F(Supervisor, TwoSawSamplesAtTheRailAreAGlitchAndThreeAFault) {
  auto& saw = sim_.board().saw_current_fake();
  run_ticks(1);
  saw.set_fault([](double) { return 0.0; });
  run_ticks(2);
  saw.clear_fault();
  sim_.run_for_ms(100);
  EXPECT_FALSE(any_fault());
  saw.set_fault([](double) { return 0.0; });
  run_ticks(3);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(Fault::saw_current_sensor));
}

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

TEST_F(Supervisor, TwoTachometerSamplesAtTheRailAreAGlitchAndThreeAFault) {
  auto& tach = sim_.board().tachometer_fake();
  run_ticks(1);
  tach.set_fault([](double) { return 5000.0; });
  run_ticks(2);
  tach.clear_fault();
  sim_.run_for_ms(100);
  EXPECT_FALSE(any_fault());
  tach.set_fault([](double) { return 5000.0; });
  run_ticks(3);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(Fault::tachometer));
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
  const double before_a = sim_.board().plant_commands().current_reference_a;
  double worst_a = 0.0;
  sim_.on_step([&] {
    worst_a =
        std::max(worst_a, std::abs(sim_.board().plant_commands().current_reference_a - before_a));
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
  // reading of a live tachometer moves within 1.5 ripple cycles (16 a turn).
  const double frozen = tach_reading();
  sim_.board().tachometer_fake().set_fault([frozen](double) { return frozen; });
  const double entry_rpm =
      entry_m_min / 60.0 / static_cast<double>(firmware::Config{}.feed_per_rpm_m_s);
  const double still_ms = std::max(40.0, 1.5 * 60000.0 / (16.0 * entry_rpm));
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

// --- ADC read failures: a composition root whose converters can fail --------------------

// A converter in front of the simulated board's that can fail its reads (a conversion
// timeout): the value it returns is the real one, so the failure is all there is to see.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor): final, only ever destroyed as itself
class FailingConverter final : public hal::AnalogInput {
 public:
  explicit FailingConverter(hal::AnalogInput& real) : real_(real) {}
  void fail(bool failing) { failing_ = failing; }

 private:
  hal::Result<hal::Counts> do_read() override {
    const hal::Result<hal::Counts> r = real_.read();
    return {r.value, failing_ ? hal::Status::timeout : r.status};
  }

  hal::AnalogInput& real_;
  bool failing_ = false;
};

// The host composition root of bench::SimulatedSaw, with the three converters behind
// FailingConverter: the firmware on the simulated board, in 1 ms steps, the background
// after each.
class SawWithFailingConverters {
 public:
  SawWithFailingConverters()
      : board_(saw::test::paper_scenario()),
        converters_{FailingConverter(board_.saw_current()), FailingConverter(board_.tachometer()),
                    FailingConverter(board_.armature_current())},
        firmware_(io(), bench::sim_scaling(), log_) {}

  void boot() {
    ASSERT_EQ(firmware_.start(), hal::Status::ok);
    run_for_ms(100);
  }
  void run_for_ms(int n) {
    for (int i = 0; i < n; ++i) {
      board_.advance(hal::Duration::milliseconds(1));
      firmware_.background();
      for (const std::uint8_t byte : board_.operator_link().take_output()) {
        if (byte != '\n') {
          partial_.push_back(static_cast<char>(byte));
        } else {
          if (partial_.rfind("T ", 0) != 0) {
            replies_.push_back(partial_);
          }
          partial_.clear();
        }
      }
    }
  }
  std::string command(const std::string& line) {
    std::vector<std::uint8_t> bytes(line.begin(), line.end());
    bytes.push_back('\n');
    board_.operator_link().inject(bytes);
    for (int i = 0; i < 500 && replies_.empty(); ++i) {
      run_for_ms(1);
    }
    if (replies_.empty()) {
      return "(no reply)";
    }
    std::string reply = replies_.front();
    replies_.erase(replies_.begin());
    return reply;
  }
  FailingConverter& converter(int channel) { return converters_[channel]; }
  const firmware::FastStatus& status() const { return firmware_.status(); }
  bool computer_selected() const { return board_.plant_commands().computer_selected; }
  double speed_rpm() { return board_.plant().truth().speed_rpm; }

 private:
  firmware::Io io() {
    auto& b = board_;
    return {converters_[0],        converters_[1],    converters_[2],
            b.drive_reference(),   b.drive_forward(), b.drive_reverse(),
            b.computer_select(),   b.alarm(),         b.emergency_stop(),
            b.drive_ready(),       b.at_loading(),    b.at_entry(),
            b.log_face_at_blade(), b.tail_at_blade(), b.forward_limit(),
            b.reverse_limit(),     b.clock(),         b.speed_loop_timer(),
            b.load_loop_timer(),   b.operator_link(), b.watchdog(),
            b.parameter_store()};
  }

  board::sim::SimBoard board_;
  FailingConverter converters_[3];
  firmware::ProductionLog log_;
  firmware::Firmware firmware_;
  std::string partial_;
  std::vector<std::string> replies_;
};

class AConverterThatFailsItsReads : public testing::TestWithParam<int> {};

TEST_P(AConverterThatFailsItsReads, HandsOverToTheBackupAndAResetKeepsItUntilMended) {
  SawWithFailingConverters saw;
  saw.boot();
  ASSERT_EQ(saw.command("COMPUTER"), "OK");
  ASSERT_EQ(saw.command("LOADED"), "OK");
  ASSERT_EQ(saw.command("START"), "OK");
  for (int i = 0; i < 5000 && saw.speed_rpm() < 100.0; ++i) {
    saw.run_for_ms(1);
  }
  ASSERT_EQ(saw.status().state, CycleState::approach);
  ASSERT_EQ(saw.status().faults, 0U);
  saw.converter(GetParam()).fail(true);
  int took = 0;
  while (saw.computer_selected() && took < 500) {
    saw.run_for_ms(1);
    ++took;
  }
  EXPECT_LE(took, firmware::info(Fault::saw_current_sensor).latency_periods * kPeriodMs);
  EXPECT_EQ(saw.status().faults, firmware::bit(Fault::saw_current_sensor));
  saw.run_for_ms(50);
  EXPECT_EQ(saw.status().state, CycleState::backup);
  // The converter still fails at rest: the cause is present, the reset keeps it.
  EXPECT_EQ(saw.command("RESET"), "ERR 11 faults remain: saw_current_sensor");
  saw.converter(GetParam()).fail(false);
  saw.run_for_ms(20);
  EXPECT_EQ(saw.command("RESET"), "OK");
  EXPECT_EQ(saw.status().faults, 0U);
}

std::string channel_name(const testing::TestParamInfo<int>& param_info) {
  switch (param_info.param) {
    case 0:
      return "saw_current";
    case 1:
      return "tachometer";
    default:
      return "armature_current";
  }
}

INSTANTIATE_TEST_SUITE_P(Channels, AConverterThatFailsItsReads, testing::Values(0, 1, 2),
                         channel_name);

// --- deadlines -------------------------------------------------------------------------

TEST_F(Supervisor, ARestartOfTheControllerIsNotAMissedDeadline) {
  run_to(CycleState::approach);
  sim_.run_for_ms(500);
  sim_.restart();
  sim_.run_for_ms(200);
  EXPECT_FALSE(latched(Fault::loop_overrun));
  EXPECT_EQ(sim_.firmware().status().overruns, 0U);
}

TEST_F(Supervisor, OneMissedSpeedTickIsAnOverrun) {
  run_to(CycleState::approach);
  shift_both_loops(hal::Duration::milliseconds(5));  // 10 ms between two ticks
  const int took = ms_until([&] { return latched(Fault::loop_overrun); }, 100);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, kPeriodMs + budget_ms(Fault::loop_overrun));
  EXPECT_EQ(sim_.firmware().status().overruns, 1U);
  sim_.run_for_ms(static_cast<int>(budget_ms(Fault::loop_overrun)));
  EXPECT_FALSE(computer_selected());
  // A deadline missed once is reported; the reset tests again from there.
  EXPECT_EQ(sim_.command("RESET"), "OK");
}

TEST_F(Supervisor, ASpeedTickAMillisecondLateIsNotAnOverrun) {
  run_to(CycleState::approach);
  shift_both_loops(hal::Duration::milliseconds(1));  // 6 ms, within the 7.5 ms allowed
  sim_.run_for_ms(200);
  EXPECT_FALSE(any_fault());
  EXPECT_TRUE(computer_selected());
}

TEST_F(Supervisor, ASpeedTickOneAndAHalfPeriodsAfterTheLastIsStillOnTime) {
  run_to(CycleState::approach);
  shift_both_loops(hal::Duration::microseconds(2500));  // 7.5 ms: the limit itself
  sim_.run_for_ms(200);
  EXPECT_FALSE(any_fault());
  shift_both_loops(hal::Duration::microseconds(3000));  // 8 ms
  sim_.run_for_ms(20);
  EXPECT_TRUE(latched(Fault::loop_overrun));
}

TEST_F(Supervisor, AStalledLoadLoopIsFoundOnTheSeventeenthTickWithoutAnAnswerAndCountedOnce) {
  run_to(CycleState::cut);
  run_to_load_tick();
  sim_.board().load_loop_timer().stop();
  run_ticks(1);   // the tick that takes the last answer
  run_ticks(16);  // sixteen without a new one
  sim_.run_for_ms(1);
  EXPECT_FALSE(latched(Fault::loop_overrun));
  EXPECT_TRUE(computer_selected());
  run_ticks(1);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(Fault::loop_overrun));
  EXPECT_EQ(sim_.firmware().status().overruns, 1U);
  sim_.run_for_ms(200);
  EXPECT_EQ(sim_.firmware().status().overruns, 1U);  // once per stall, however long
  EXPECT_FALSE(computer_selected());
}

TEST_F(Supervisor, ASaveStillUnderWayExcusesALateTickAfterOthersRanInIt) {
  // A save whose erase lets the loops run for a while and then stalls the CPU: the tick
  // after the stall is late, and the save is still under way (nothing has changed since
  // the tick before the stall), so it is excused.
  ASSERT_EQ(sim_.state(), CycleState::idle);
  sim_.board().parameter_store().on_erase([&] {
    sim_.board().advance(hal::Duration::milliseconds(20));
    sim_.board().stall(hal::Duration::milliseconds(100));
    sim_.board().advance(hal::Duration::milliseconds(20));
  });
  ASSERT_EQ(sim_.command("SAVE"), "OK saved sequence=1");
  sim_.run_for_ms(200);
  EXPECT_FALSE(latched(Fault::loop_overrun));
  EXPECT_EQ(sim_.firmware().status().overruns, 0U);
}

// --- the operator link -----------------------------------------------------------------

class LinkSilentInAMovingState : public SupervisorFixture<testing::TestWithParam<CycleState>> {};

TEST_P(LinkSilentInAMovingState, TimesOutAndStops) {
  ASSERT_EQ(set("link_timeout_s", "0.2").rfind("OK", 0), 0U);
  ASSERT_EQ(sim_.command("REMOTE ON"), "OK remote on");
  keep_link_alive(true);
  run_to(GetParam());
  keep_link_alive(false);
  ASSERT_FALSE(latched(Fault::link_timeout));
  const int took = ms_until([&] { return latched(Fault::link_timeout); }, 2000);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, 200.0 + 40.0 + budget_ms(Fault::link_timeout));
  ASSERT_TRUE(sim_.run_until([&] { return sim_.state() == CycleState::stopped; }, 10.0));
}

INSTANTIATE_TEST_SUITE_P(States, LinkSilentInAMovingState,
                         testing::Values(CycleState::entry, CycleState::tail_stop,
                                         CycleState::return_to_loading, CycleState::hold),
                         state_name);

class LinkSilentAtRest : public SupervisorFixture<testing::TestWithParam<CycleState>> {};

TEST_P(LinkSilentAtRest, IsNoFault) {
  ASSERT_EQ(set("link_timeout_s", "0.2").rfind("OK", 0), 0U);
  ASSERT_EQ(sim_.command("REMOTE ON"), "OK remote on");
  keep_link_alive(true);
  run_to(GetParam());
  keep_link_alive(false);
  const CycleState at = sim_.state();
  sim_.run_for_ms(1000);
  EXPECT_EQ(sim_.state(), at);
  EXPECT_FALSE(latched(Fault::link_timeout));
}

INSTANTIATE_TEST_SUITE_P(States, LinkSilentAtRest,
                         testing::Values(CycleState::idle, CycleState::set_next_board,
                                         CycleState::stopped, CycleState::backup),
                         state_name);

TEST_F(Supervisor, ALinkSilentForExactlyTheTimeoutHasNotYetTimedOut) {
  ASSERT_EQ(set("link_timeout_s", "0.2").rfind("OK", 0), 0U);
  ASSERT_EQ(sim_.command("REMOTE ON"), "OK remote on");
  keep_link_alive(true);
  run_to(CycleState::approach);
  keep_link_alive(false);
  // The last line arrives exactly with a 40 ms window (windows end on multiples of
  // 40 ms since boot): the window 200 ms later finds it silent for exactly the timeout,
  // the next one for longer.
  const auto now_ms = [&] { return sim_.board().now().since_boot().count_us() / 1000; };
  while (now_ms() % 40 != 39) {
    sim_.run_for_ms(1);
  }
  sim_.inject({'\n'});
  sim_.run_for_ms(1);
  ASSERT_EQ(now_ms() % 40, 0);
  sim_.run_for_ms(200 + 10);
  EXPECT_FALSE(latched(Fault::link_timeout));
  sim_.run_for_ms(40);
  EXPECT_TRUE(latched(Fault::link_timeout));
}

TEST_F(Supervisor, WithoutRemoteControlASilentLinkIsNoFault) {
  ASSERT_EQ(set("link_timeout_s", "0.2").rfind("OK", 0), 0U);
  run_to(CycleState::approach);
  sim_.run_for_ms(1000);
  EXPECT_FALSE(latched(Fault::link_timeout));
}

// --- identification --------------------------------------------------------------------

TEST_F(Supervisor, AnEstimatorThatRejectsWindowAfterWindowHandsOverToTheBackup) {
  // A long entry, so the estimate is in well before the cut; then a reading below the
  // no-load current (above half of it, so the sensor rule stays quiet): every RLS update
  // would make K_j negative and is rejected.
  ASSERT_EQ(set("entry_length_m", "1").rfind("OK", 0), 0U);
  ASSERT_EQ(set("estimator_reject_limit", "5").rfind("OK", 0), 0U);
  run_to(CycleState::entry);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().cut_position_m > 0.3; }, 20.0));
  ASSERT_FALSE(any_fault());
  sim_.board().saw_current_fake().set_fault([](double) { return 12.0; });
  const int took = ms_until([&] { return latched(Fault::estimator_unhealthy); }, 3000);
  ASSERT_GE(took, 0);
  // Within the entry, long before the rule for an entry without an estimate (1 m on).
  EXPECT_LT(sim_.plant().truth().cut_position_m, 0.6);
  EXPECT_FALSE(latched(Fault::saw_current_sensor));
  sim_.run_for_ms(static_cast<int>(budget_ms(Fault::estimator_unhealthy)));
  EXPECT_FALSE(computer_selected());
  // The rejections count only while identifying: in the backup the cause is gone.
  sim_.run_for_ms(100);
  EXPECT_EQ(sim_.state(), CycleState::backup);
  EXPECT_EQ(sim_.command("RESET"), "OK");
}

class RejectedWindows : public SupervisorFixture<testing::TestWithParam<int>> {};

TEST_P(RejectedWindows, ReachingTheRejectLimitIsAFaultOneShortOfItIsNot) {
  // With the estimate in, windows whose reading is far below the no-load current make
  // every RLS step negative: each is rejected, and the first normal one after them is
  // accepted again. estimator_reject_limit = 4: three such windows in a row are no
  // fault, four are.
  const int windows = GetParam();
  ASSERT_EQ(set("entry_length_m", "1").rfind("OK", 0), 0U);
  ASSERT_EQ(set("estimator_reject_limit", "4").rfind("OK", 0), 0U);
  run_to(CycleState::entry);
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().cut_position_m > 0.3; }, 20.0));
  run_to_load_tick();
  sim_.board().saw_current_fake().set_fault([](double) { return 9.5; });  // above I0 / 2
  run_ticks(static_cast<std::uint64_t>(windows) * firmware::kTicksPerWindow);
  sim_.board().saw_current_fake().clear_fault();
  sim_.run_for_ms(200);
  EXPECT_EQ(latched(Fault::estimator_unhealthy), windows >= 4) << windows << " windows";
  EXPECT_FALSE(latched(Fault::saw_current_sensor));
}

INSTANTIATE_TEST_SUITE_P(Windows, RejectedWindows, testing::Values(3, 4));

TEST_F(Supervisor, ANonFiniteEstimateInTheCutHandsOverToTheBackup) {
  run_to(CycleState::cut);
  sim_.firmware().inject_non_finite_estimate();
  const int took = ms_until([&] { return latched(Fault::estimator_unhealthy); }, 200);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, 40.0 + kPeriodMs);
  sim_.run_for_ms(static_cast<int>(budget_ms(Fault::estimator_unhealthy)));
  EXPECT_FALSE(computer_selected());
  sim_.run_for_ms(100);
  EXPECT_EQ(sim_.command("RESET"), "OK");  // one bad estimate: the cause has gone
}

TEST_F(Supervisor, ANonFiniteEstimateCountsOnlyWhereAnEstimateIsUsed) {
  // The corrupted estimate waits for the next one the loop uses: the entry.
  sim_.firmware().inject_non_finite_estimate();
  sim_.run_for_ms(500);
  EXPECT_FALSE(any_fault());
  run_to(CycleState::entry);
  EXPECT_FALSE(latched(Fault::estimator_unhealthy));
  ASSERT_TRUE(sim_.run_until([&] { return latched(Fault::estimator_unhealthy); }, 1.0));
  EXPECT_EQ(sim_.firmware().status().state, CycleState::backup);
}

// --- what an operator reset tests --------------------------------------------------------

TEST_F(Supervisor, ADriveReadyDropoutOfOneSampleIsAGlitchAndTwoAFault) {
  run_ticks(1);
  sim_.plant().drive().set_faulted(true);
  run_ticks(1);
  sim_.plant().drive().set_faulted(false);
  sim_.run_for_ms(50);
  EXPECT_FALSE(any_fault());
  sim_.plant().drive().set_faulted(true);
  run_ticks(2);
  sim_.run_for_ms(1);
  EXPECT_TRUE(latched(Fault::drive_not_ready));
}

TEST_F(Supervisor, ResetKeepsADriveThatIsStillNotReady) {
  sim_.plant().drive().set_faulted(true);
  sim_.run_for_ms(50);
  EXPECT_TRUE(latched(Fault::drive_not_ready));
  EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: drive_not_ready");
  sim_.plant().drive().set_faulted(false);
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET"), "OK");
}

class TravelLimitAtRest : public SupervisorFixture<testing::TestWithParam<bool>> {};

TEST_P(TravelLimitAtRest, ResetKeepsItWhileTheSwitchIsActive) {
  auto& limit = GetParam() ? sim_.board().forward_limit_fake() : sim_.board().reverse_limit_fake();
  limit.set_fault([](bool) { return true; });
  sim_.run_for_ms(20);
  EXPECT_TRUE(latched(Fault::travel_limit));
  EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: travel_limit");
  limit.clear_fault();
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET"), "OK");
}

INSTANTIATE_TEST_SUITE_P(Switches, TravelLimitAtRest, testing::Values(true, false),
                         [](const testing::TestParamInfo<bool>& p) {
                           return std::string(p.param ? "forward" : "reverse");
                         });

TEST_F(Supervisor, OvercurrentTripsOnlyAboveTheMarginAndResetKeepsItWhileItLasts) {
  // At rest the load is the reading less I0: 18 A. Just under setpoint + margin (23.9 A
  // of load) for longer than the overcurrent time is no trip; just over it is.
  const firmware::Config c{};
  const double threshold_a =
      static_cast<double>(c.no_load_current_a + c.current_setpoint_a + c.overcurrent_margin_a);
  auto& saw = sim_.board().saw_current_fake();
  saw.set_fault([threshold_a](double) { return threshold_a - 0.3; });
  sim_.run_for_ms(1000);
  EXPECT_FALSE(any_fault());
  saw.set_fault([threshold_a](double) { return threshold_a + 0.3; });
  const int took = ms_until([&] { return latched(Fault::overcurrent); }, 1000);
  ASSERT_GE(took, 0);
  EXPECT_GE(took, ms(c.overcurrent_time_s) - kPeriodMs);
  EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: overcurrent");
  saw.clear_fault();
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET"), "OK");
}

TEST_F(Supervisor, AnOverloadShorterThanTheOvercurrentTimeIsNoTrip) {
  const firmware::Config c{};
  run_ticks(1);
  sim_.board().saw_current_fake().set_fault([](double a) { return a + 30.0; });
  sim_.run_for_ms(static_cast<int>(ms(c.overcurrent_time_s)) - 10);
  sim_.board().saw_current_fake().clear_fault();
  sim_.run_for_ms(500);
  EXPECT_FALSE(any_fault());
}

TEST_F(Supervisor, ResetClearsTheWarningsAndDeadlinesOnceReported) {
  // A missed deadline, a defaulted store and a tail-sensor disagreement are events: once
  // latched and reported, a reset clears them.
  sim_.board().stall(hal::Duration::milliseconds(50));
  sim_.run_for_ms(20);
  ASSERT_TRUE(latched(Fault::loop_overrun));
  sim_.run_for_ms(100);  // the next 40 ms answers find their windows in step again
  EXPECT_EQ(sim_.command("RESET"), "OK");
  EXPECT_FALSE(any_fault());
}

TEST(SupervisorAtBoot, ResetClearsTheDefaultedParametersWarning) {
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.board().parameter_store().image()[5] = 0x00;  // a corrupt store
  sim.boot();
  ASSERT_EQ(sim.command("FAULTS"), "OK parameters_defaulted");
  EXPECT_EQ(sim.command("RESET"), "OK");
  sim.run_for_ms(20);
  EXPECT_EQ(sim.command("FAULTS"), "OK none");
}

// --- FaultSet and Debounce ---------------------------------------------------------------

TEST(Debounce, CountsOnlyAnUnbrokenRunOfTheCondition) {
  firmware::Debounce d;
  EXPECT_FALSE(d.update(true, 3));
  EXPECT_FALSE(d.update(true, 3));
  EXPECT_TRUE(d.update(true, 3));
  EXPECT_TRUE(d.update(true, 3));
  EXPECT_FALSE(d.update(false, 3));  // a break starts the count again
  EXPECT_FALSE(d.update(true, 3));
  EXPECT_FALSE(d.update(true, 3));
  EXPECT_TRUE(d.update(true, 3));
  d.clear();
  EXPECT_FALSE(d.update(true, 3));
}

TEST(Debounce, ALimitOfOneIsTheConditionItself) {
  firmware::Debounce d;
  EXPECT_TRUE(d.update(true, 1));
  EXPECT_FALSE(d.update(false, 1));
  EXPECT_TRUE(d.update(true, 1));
}

TEST(Debounce, AnAbsentConditionNeverCountsWhateverTheLimit) {
  firmware::Debounce d;
  EXPECT_FALSE(d.update(false, 0));
  EXPECT_TRUE(d.update(true, 0));
  EXPECT_FALSE(d.update(false, 0));
}

TEST(Debounce, ALimitRaisedWhileTheConditionHoldsCountsOnFromTheOldOne) {
  // A parameter change (a longer overcurrent time, say) while the condition holds: the
  // count stands at the old limit, and the new one needs only the difference more.
  firmware::Debounce d;
  for (int i = 0; i < 10; ++i) {
    d.update(true, 3);
  }
  EXPECT_FALSE(d.update(true, 5));
  EXPECT_TRUE(d.update(true, 5));
}

TEST(Debounce, ALongRunEndsAtTheFirstBreak) {
  firmware::Debounce d;
  for (int i = 0; i < 100000; ++i) {
    ASSERT_EQ(d.update(true, 40), i >= 39);
  }
  EXPECT_FALSE(d.update(false, 40));
  for (int i = 0; i < 39; ++i) {
    EXPECT_FALSE(d.update(true, 40));
  }
  EXPECT_TRUE(d.update(true, 40));
}

TEST(FaultSet, LatchesUntilAResetFindsTheCauseGone) {
  firmware::FaultSet f;
  EXPECT_FALSE(f.any());
  f.raise(Fault::overcurrent);
  f.raise(Fault::tachometer);
  EXPECT_TRUE(f.any());
  EXPECT_TRUE(f.is_latched(Fault::overcurrent));
  EXPECT_FALSE(f.is_latched(Fault::emergency_stop));
  // The cause of the overcurrent has gone, that of the tachometer has not.
  f.set_causes(firmware::bit(Fault::overcurrent) | firmware::bit(Fault::tachometer),
               firmware::bit(Fault::tachometer));
  EXPECT_TRUE(f.is_latched(Fault::overcurrent));  // latched until the reset
  EXPECT_EQ(f.reset(), firmware::bit(Fault::tachometer));
  EXPECT_FALSE(f.is_latched(Fault::overcurrent));
  EXPECT_TRUE(f.is_latched(Fault::tachometer));
  // Causes outside the mask are left as they are.
  f.set_causes(firmware::bit(Fault::overcurrent), 0U);
  EXPECT_EQ(f.reset(), firmware::bit(Fault::tachometer));
  f.set_causes(firmware::bit(Fault::tachometer), 0U);
  EXPECT_EQ(f.reset(), 0U);
  EXPECT_FALSE(f.any());
  EXPECT_EQ(f.latched(), 0U);
}

TEST(FaultSet, RaiseAllLatchesEveryFaultOfTheWordWithItsCause) {
  firmware::FaultSet f;
  const std::uint32_t slow =
      firmware::bit(Fault::estimator_unhealthy) | firmware::bit(Fault::link_timeout);
  f.raise_all(slow);
  EXPECT_EQ(f.latched(), slow);
  EXPECT_EQ(f.reset(), slow);  // their causes are present until a detector says otherwise
  f.set_causes(slow, 0U);
  EXPECT_EQ(f.reset(), 0U);
}

TEST(FaultSet, TheMostSevereLatchedReactionDecides) {
  firmware::FaultSet none;
  EXPECT_EQ(none.worst(), Reaction::warn);
  for (int i = 0; i < firmware::kFaultCount; ++i) {
    const auto fault = static_cast<Fault>(i);
    firmware::FaultSet f;
    f.raise(fault);
    EXPECT_EQ(f.worst(), firmware::info(fault).reaction) << firmware::info(fault).name;
  }
  firmware::FaultSet f;
  f.raise(Fault::tail_sensor_disagree);
  EXPECT_EQ(f.worst(), Reaction::warn);
  f.raise(Fault::link_timeout);
  EXPECT_EQ(f.worst(), Reaction::controlled_stop);
  f.raise(Fault::loop_overrun);
  EXPECT_EQ(f.worst(), Reaction::backup);
  f.raise(Fault::emergency_stop);
  EXPECT_EQ(f.worst(), Reaction::immediate_stop);
  f.set_causes(firmware::kAllFaults, firmware::bit(Fault::link_timeout));
  f.reset();
  EXPECT_EQ(f.worst(), Reaction::controlled_stop);
}

}  // namespace

// The supervisor's deadline rules to the tick (a missed or late 5 ms tick, a stalled 40 ms
// loop, a save under way) and the operator link's timeout under REMOTE.
#include <gtest/gtest.h>

#include "supervisor_fixture.hpp"

namespace saw::test {
namespace {

// --- deadlines -------------------------------------------------------------------------

TEST_F(Supervisor, ARestartOfTheControllerIsNotAMissedDeadline) {
  run_to(CycleState::approach);
  sim_.run_for_ms(500);
  sim_.power_cycle();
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

}  // namespace
}  // namespace saw::test

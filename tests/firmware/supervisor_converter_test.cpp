// The supervisor when a converter fails its reads (a conversion timeout): each channel
// hands over to the backup, and an operator reset keeps it there until the converter is
// mended.
#include <gtest/gtest.h>

#include <string>

#include "board/sim/sim_board.hpp"
#include "supervisor_fixture.hpp"

namespace saw::test {
namespace {

using Channel = board::sim::SimAnalogInput& (board::sim::SimBoard::*)();

struct FailingChannel {
  const char* name;
  Channel fake;
};

class AConverterThatFailsItsReads
    : public SupervisorFixture<testing::TestWithParam<FailingChannel>> {
 protected:
  board::sim::SimAnalogInput& converter() { return (sim_.board().*GetParam().fake)(); }
};

TEST_P(AConverterThatFailsItsReads, HandsOverToTheBackupAndAResetKeepsItUntilMended) {
  ASSERT_EQ(sim_.command("START"), "OK");
  ASSERT_TRUE(sim_.run_until([&] { return sim_.plant().truth().speed_rpm >= 100.0; }, 5.0));
  ASSERT_EQ(sim_.state(), CycleState::approach);
  ASSERT_FALSE(any_fault());
  converter().fail_reads(true);
  const int took = ms_until([&] { return !computer_selected(); }, 500);
  ASSERT_GE(took, 0);
  EXPECT_LE(took, firmware::info(Fault::saw_current_sensor).latency_periods * kPeriodMs);
  EXPECT_EQ(sim_.firmware().status().faults, firmware::bit(Fault::saw_current_sensor));
  sim_.run_for_ms(50);
  EXPECT_EQ(sim_.state(), CycleState::backup);
  // The converter still fails at rest: the cause is present, the reset keeps it.
  EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: saw_current_sensor");
  converter().fail_reads(false);
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET"), "OK");
  EXPECT_FALSE(any_fault());
}

INSTANTIATE_TEST_SUITE_P(
    Channels, AConverterThatFailsItsReads,
    testing::Values(FailingChannel{"saw_current", &board::sim::SimBoard::saw_current_fake},
                    FailingChannel{"tachometer", &board::sim::SimBoard::tachometer_fake},
                    FailingChannel{"armature_current",
                                   &board::sim::SimBoard::armature_current_fake}),
    [](const testing::TestParamInfo<FailingChannel>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace saw::test

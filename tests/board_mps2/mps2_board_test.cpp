// The bench wires the emulated board to the simulated board's plant: the two board
// files must describe the same converters and the same contacts.
#include <gtest/gtest.h>

#include "board/mps2/board.hpp"
#include "board/sim/board.hpp"

namespace {
namespace mps2 = board::mps2;
namespace sim = board::sim;

void expect_same(const hal::AnalogScaling& a, const hal::AnalogScaling& b, const char* what) {
  EXPECT_EQ(a.physical_at_zero, b.physical_at_zero) << what;
  EXPECT_EQ(a.physical_per_count, b.physical_per_count) << what;
  EXPECT_EQ(a.max_counts, b.max_counts) << what;
}

TEST(Mps2Board, AnalogScalingIsTheSimulatedBoards) {
  expect_same(mps2::kSawCurrentScaling, sim::kSawCurrentScaling, "saw current");
  expect_same(mps2::kTachometerScaling, sim::kTachometerScaling, "tachometer");
  expect_same(mps2::kArmatureCurrentScaling, sim::kArmatureCurrentScaling, "armature current");
  expect_same(mps2::kDriveReferenceScaling, sim::kDriveReferenceScaling, "drive reference");
}

TEST(Mps2Board, PinPolarityIsTheSimulatedBoardsInFrameOrder) {
  const hal::Polarity inputs[] = {sim::kEmergencyStopPolarity, sim::kDriveReadyPolarity,
                                  sim::kAtLoadingPolarity,     sim::kAtEntryPolarity,
                                  sim::kLogFacePolarity,       sim::kTailPolarity,
                                  sim::kForwardLimitPolarity,  sim::kReverseLimitPolarity};
  const hal::Polarity outputs[] = {sim::kDriveForwardPolarity, sim::kDriveReversePolarity,
                                   sim::kComputerSelectPolarity, sim::kAlarmPolarity};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(mps2::kInputPolarity[i], inputs[i]) << "input " << i;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(mps2::kOutputPolarity[i], outputs[i]) << "output " << i;
  }
  EXPECT_EQ(mps2::kOutputResetLevel, sim::kOutputResetLevel);
}

TEST(Mps2Board, TimerAndUartArithmetic) {
  // The CMSDK timer interrupts every reload + 1 clocks.
  EXPECT_EQ(mps2::timer_reload(mps2::kSpeedLoopPeriod) + 1U, 125'000U);
  EXPECT_EQ(mps2::timer_reload(mps2::kLoadLoopPeriod) + 1U, 1'000'000U);
  EXPECT_EQ(mps2::kTicksPerLoadTick, 8);
  // 25 MHz / 115 200 = 217: 0.03 % fast, well inside a UART's tolerance.
  EXPECT_EQ(mps2::baud_divider(115200), 217U);
  const double actual = 25e6 / mps2::baud_divider(115200);
  EXPECT_LT(std::abs(actual - 115200.0) / 115200.0, 0.005);
  EXPECT_EQ(mps2::watchdog_load(hal::Duration::milliseconds(100)), 2'500'000U);
}

}  // namespace

// The STM32F407 board file against itself (no pin used twice) and against the simulated
// board, whose polarities and scaling the bench wires the virtual sawmill to.
#include <gtest/gtest.h>

#include "board/sim/board.hpp"
#include "board/stm32f407/board.hpp"

namespace {

namespace f4 = board::stm32f407;
namespace sim = board::sim;

TEST(Stm32f407Board, PinNumbersExistOnAPort) {
  // (That no pin is used twice is a static_assert in board.hpp.)
  for (const f4::Pin& p : f4::kUsedPins) {
    EXPECT_LT(p.number, 16U);
    EXPECT_LE(static_cast<int>(p.port), static_cast<int>(f4::Port::e));  // LQFP100: A..E
  }
}

TEST(Stm32f407Board, DuplicateDetected) {
  // The check itself can fail: the same pin under two names.
  const f4::Pin pins[] = {
      f4::kDriveForwardPin, f4::kAlarmPin, {f4::Port::d, 8U, hal::Polarity::active_low}};
  EXPECT_FALSE(f4::pins_distinct(pins));
  const f4::Pin other_port[] = {f4::kDriveForwardPin,
                                {f4::Port::e, 8U, hal::Polarity::active_high}};
  EXPECT_TRUE(f4::pins_distinct(other_port));
}

TEST(Stm32f407Board, FixedFunctionPins) {
  // DAC channel 1 is PA4 and USART2 AF7 is PA2/PA3 on the chip; the ADC channels are the
  // ADC123_IN10..12 pins PC0..PC2.
  EXPECT_EQ(f4::kDriveReferenceOutput.pin.port, f4::Port::a);
  EXPECT_EQ(f4::kDriveReferenceOutput.pin.number, 4U);
  EXPECT_EQ(f4::kLinkTxPin.number, 2U);
  EXPECT_EQ(f4::kLinkRxPin.number, 3U);
  const f4::AnalogPin inputs[] = {f4::kSawCurrentInput, f4::kTachometerInput,
                                  f4::kArmatureCurrentInput};
  for (const f4::AnalogPin& a : inputs) {
    EXPECT_EQ(a.pin.port, f4::Port::c);
    EXPECT_EQ(a.channel, 10U + a.pin.number);
  }
}

TEST(Stm32f407Board, WaveformPinsReachAdc2) {
  // PC3 is ADC123_IN13 and PC4 ADC12_IN14 (DS8626 pinout): both on ADC2, and apart from
  // the 5 ms sampler's PC0..PC2 on ADC1.
  const f4::AnalogPin inputs[] = {f4::kPhaseCurrentInput, f4::kPhaseVoltageInput};
  for (const f4::AnalogPin& a : inputs) {
    EXPECT_EQ(a.pin.port, f4::Port::c);
    EXPECT_EQ(a.channel, 10U + a.pin.number);
  }
  EXPECT_EQ(f4::kPhaseCurrentInput.pin.number, 3U);
  EXPECT_EQ(f4::kPhaseVoltageInput.pin.number, 4U);
  EXPECT_LE(f4::kPhaseVoltageInput.channel, 15U);  // ADC12_IN0..15: on ADC2 as well
}

TEST(Stm32f407Board, PolaritiesMatchTheSimulatedBoard) {
  EXPECT_EQ(f4::kDriveForwardPin.polarity, sim::kDriveForwardPolarity);
  EXPECT_EQ(f4::kDriveReversePin.polarity, sim::kDriveReversePolarity);
  EXPECT_EQ(f4::kComputerSelectPin.polarity, sim::kComputerSelectPolarity);
  EXPECT_EQ(f4::kAlarmPin.polarity, sim::kAlarmPolarity);
  EXPECT_EQ(f4::kEmergencyStopPin.polarity, sim::kEmergencyStopPolarity);
  EXPECT_EQ(f4::kDriveReadyPin.polarity, sim::kDriveReadyPolarity);
  EXPECT_EQ(f4::kAtLoadingPin.polarity, sim::kAtLoadingPolarity);
  EXPECT_EQ(f4::kAtEntryPin.polarity, sim::kAtEntryPolarity);
  EXPECT_EQ(f4::kLogFacePin.polarity, sim::kLogFacePolarity);
  EXPECT_EQ(f4::kTailPin.polarity, sim::kTailPolarity);
  EXPECT_EQ(f4::kForwardLimitPin.polarity, sim::kForwardLimitPolarity);
  EXPECT_EQ(f4::kReverseLimitPin.polarity, sim::kReverseLimitPolarity);
  // A dead controller (alarm de-energised, low) shows the alarm.
  EXPECT_EQ(hal::to_state(hal::Level::low, f4::kAlarmPin.polarity), hal::State::active);
}

void expect_same(const hal::AnalogScaling& a, const hal::AnalogScaling& b) {
  EXPECT_FLOAT_EQ(a.physical_at_zero, b.physical_at_zero);
  EXPECT_FLOAT_EQ(a.physical_per_count, b.physical_per_count);
  EXPECT_EQ(a.max_counts, b.max_counts);
}

TEST(Stm32f407Board, ScalingMatchesTheSimulatedBoard) {
  expect_same(f4::kSawCurrentInput.scaling, sim::kSawCurrentScaling);
  expect_same(f4::kTachometerInput.scaling, sim::kTachometerScaling);
  expect_same(f4::kArmatureCurrentInput.scaling, sim::kArmatureCurrentScaling);
  expect_same(f4::kDriveReferenceOutput.scaling, sim::kDriveReferenceScaling);
  EXPECT_FLOAT_EQ(f4::kSawCurrentInput.scaling.full_scale(), 150.0F);
  EXPECT_FLOAT_EQ(f4::kTachometerInput.scaling.to_physical(2048), 0.0F);
  EXPECT_FLOAT_EQ(f4::kArmatureCurrentInput.scaling.to_physical(0), -100.0F);
  EXPECT_EQ(f4::kDriveReferenceOutput.scaling.to_counts(0.0F), 2048U);
}

TEST(Stm32f407Board, WaveformMatchesTheSimulatedBoard) {
  expect_same(f4::kPhaseCurrentInput.scaling, sim::kPhaseCurrentScaling);
  expect_same(f4::kPhaseVoltageInput.scaling, sim::kPhaseVoltageScaling);
  EXPECT_EQ(f4::kWaveformRateHz, sim::kWaveformRateHz);
  EXPECT_EQ(f4::kWaveformRingPairs, sim::kWaveformRingSamples);
  EXPECT_FLOAT_EQ(f4::kPhaseCurrentInput.scaling.to_physical(0), -300.0F);
  EXPECT_FLOAT_EQ(f4::kPhaseVoltageInput.scaling.to_physical(0), -700.0F);
  EXPECT_FLOAT_EQ(f4::kPhaseVoltageInput.scaling.to_physical(2048), 0.0F);
}

TEST(Stm32f407Board, DacBufferRangeIsAbout88Amps) {
  // DS8626: the buffered output is linear from 0.2 V to VDDA - 0.2 V.
  EXPECT_EQ(f4::kDacLinearMinCounts, 248U);
  EXPECT_EQ(f4::kDacLinearMaxCounts, 3847U);
  const hal::AnalogScaling& s = f4::kDriveReferenceOutput.scaling;
  EXPECT_NEAR(static_cast<double>(s.to_physical(f4::kDacLinearMinCounts)), -87.89, 0.01);
  EXPECT_NEAR(static_cast<double>(s.to_physical(f4::kDacLinearMaxCounts)), 87.84, 0.01);
}

}  // namespace

// The register map of registers.hpp against RM0090's literal addresses, bit positions and
// IRQ numbers (a typo there is silent on the target), and the ADC register values the
// samplers program, packed by adc_packing.hpp.
#include <gtest/gtest.h>

#include "board/stm32f407/adc_packing.hpp"
#include "board/stm32f407/board.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Registers, PeripheralBases) {
  // RM0090 table 1 (memory map).
  EXPECT_EQ(reg::rcc::kBase, 0x40023800U);
  EXPECT_EQ(reg::flash::kBase, 0x40023C00U);
  EXPECT_EQ(reg::iwdg::kBase, 0x40003000U);
  EXPECT_EQ(reg::usart::kUsart2, 0x40004400U);
  EXPECT_EQ(reg::tim::kTim2, 0x40000000U);
  EXPECT_EQ(reg::tim::kTim3, 0x40000400U);
  EXPECT_EQ(reg::tim::kTim5, 0x40000C00U);
  EXPECT_EQ(reg::adc::kAdc1, 0x40012000U);
  EXPECT_EQ(reg::adc2::kBase, 0x40012100U);
  EXPECT_EQ(reg::dma::kDma2, 0x40026400U);
  EXPECT_EQ(reg::dac::kBase, 0x40007400U);
  EXPECT_EQ(reg::pwr::kCr, 0x40007000U);
  EXPECT_EQ(port_base(Port::a), 0x40020000U);
  EXPECT_EQ(port_base(Port::d), 0x40020C00U);
  EXPECT_EQ(port_base(Port::e), 0x40021000U);
  EXPECT_EQ(reg::dbgmcu::kApb1Fz, 0xE0042008U);
}

TEST(Stm32f407Registers, KeyRegisterOffsets) {
  EXPECT_EQ(reg::rcc::kPllcfgr, 0x40023804U);
  EXPECT_EQ(reg::rcc::kCfgr, 0x40023808U);
  EXPECT_EQ(reg::rcc::kApb1enr, 0x40023840U);
  EXPECT_EQ(reg::rcc::kCsr, 0x40023874U);
  EXPECT_EQ(reg::flash::kSr, 0x40023C0CU);
  EXPECT_EQ(reg::flash::kCr, 0x40023C10U);
  EXPECT_EQ(reg::iwdg::kSr, 0x4000300CU);
  EXPECT_EQ(reg::adc::kJsqr, 0x40012038U);
  EXPECT_EQ(reg::adc::kJdr1, 0x4001203CU);
  EXPECT_EQ(reg::adc::kCcr, 0x40012304U);
  EXPECT_EQ(reg::dac::kDhr12r1, 0x40007408U);
  EXPECT_EQ(reg::usart::kBrr, 0x08U);
  EXPECT_EQ(reg::gpio::kBsrr, 0x18U);
  EXPECT_EQ(reg::tim::kCcr1, 0x34U);
  EXPECT_EQ(reg::tim::kCnt, 0x24U);
  EXPECT_EQ(reg::tim::kPsc, 0x28U);
  EXPECT_EQ(reg::tim::kArr, 0x2CU);
}

TEST(Stm32f407Registers, Adc2Registers) {
  // RM0090 13.13: ADC2 has ADC1's layout at 0x100 on.
  EXPECT_EQ(reg::adc2::kSr, 0x40012100U);
  EXPECT_EQ(reg::adc2::kCr1, 0x40012104U);
  EXPECT_EQ(reg::adc2::kCr2, 0x40012108U);
  EXPECT_EQ(reg::adc2::kSmpr1, 0x4001210CU);
  EXPECT_EQ(reg::adc2::kSmpr2, 0x40012110U);
  EXPECT_EQ(reg::adc2::kSqr1, 0x4001212CU);
  EXPECT_EQ(reg::adc2::kSqr2, 0x40012130U);
  EXPECT_EQ(reg::adc2::kSqr3, 0x40012134U);
  EXPECT_EQ(reg::adc2::kDr, 0x4001214CU);
  EXPECT_EQ(reg::adc::kSrOvr, 1U << 5U);
  EXPECT_EQ(reg::adc::kCr2Dma, 1U << 8U);
  EXPECT_EQ(reg::adc::kCr2Dds, 1U << 9U);
  EXPECT_EQ(reg::adc::kCr2ExtselShift, 24U);
  EXPECT_EQ(reg::adc::kExtselTim3Trgo, 0x8U);  // EXTSEL 1000
  EXPECT_EQ(reg::adc::kCr2ExtenShift, 28U);
  EXPECT_EQ(reg::adc::kSqr1LShift, 20U);
}

TEST(Stm32f407Registers, Dma2Streams) {
  // RM0090 10.5: SxCR at 0x10 + 0x18 x stream, then NDTR, PAR, M0AR.
  EXPECT_EQ(reg::dma::stream(0U), 0x40026410U);
  EXPECT_EQ(reg::dma::stream(2U), 0x40026440U);
  EXPECT_EQ(reg::dma::stream(7U), 0x400264B8U);
  EXPECT_EQ(reg::dma::stream(2U) + reg::dma::kSxNdtr, 0x40026444U);
  EXPECT_EQ(reg::dma::stream(2U) + reg::dma::kSxPar, 0x40026448U);
  EXPECT_EQ(reg::dma::stream(2U) + reg::dma::kSxM0ar, 0x4002644CU);
  EXPECT_EQ(reg::dma::kLisr, 0x40026400U);
  EXPECT_EQ(reg::dma::kHisr, 0x40026404U);
  EXPECT_EQ(reg::dma::kLifcr, 0x40026408U);
  EXPECT_EQ(reg::dma::kHifcr, 0x4002640CU);
  EXPECT_EQ(reg::dma::status(2U), reg::dma::kLisr);
  EXPECT_EQ(reg::dma::status(5U), reg::dma::kHisr);
  EXPECT_EQ(reg::dma::flag_clear(3U), reg::dma::kLifcr);
  EXPECT_EQ(reg::dma::flag_clear(4U), reg::dma::kHifcr);
}

TEST(Stm32f407Registers, Dma2FlagsAndControl) {
  // DMA_LISR: stream 2's FEIF2 16, DMEIF2 18, TEIF2 19, HTIF2 20, TCIF2 21.
  const unsigned s2 = reg::dma::flag_shift(2U);
  EXPECT_EQ(reg::dma::kFlagFe << s2, 1U << 16U);
  EXPECT_EQ(reg::dma::kFlagDme << s2, 1U << 18U);
  EXPECT_EQ(reg::dma::kFlagTe << s2, 1U << 19U);
  EXPECT_EQ(reg::dma::kFlagHt << s2, 1U << 20U);
  EXPECT_EQ(reg::dma::kFlagTc << s2, 1U << 21U);
  // The other groups: 0, 6, 16, 22 in each register; TCIF1 is bit 11, HTIF7 bit 26.
  const unsigned shifts[] = {0U, 6U, 16U, 22U, 0U, 6U, 16U, 22U};
  for (unsigned n = 0U; n < reg::dma::kStreams; ++n) {
    EXPECT_EQ(reg::dma::flag_shift(n), shifts[n]) << n;
  }
  EXPECT_EQ(reg::dma::kFlagTc << reg::dma::flag_shift(1U), 1U << 11U);
  EXPECT_EQ(reg::dma::kFlagHt << reg::dma::flag_shift(7U), 1U << 26U);
  EXPECT_EQ(reg::dma::kFlagsAll, 0x3DU);
  // DMA_SxCR.
  EXPECT_EQ(reg::dma::kCrEn, 1U << 0U);
  EXPECT_EQ(reg::dma::kCrCirc, 1U << 8U);
  EXPECT_EQ(reg::dma::kCrMinc, 1U << 10U);
  EXPECT_EQ(reg::dma::kCrPsizeShift, 11U);
  EXPECT_EQ(reg::dma::kCrMsizeShift, 13U);
  EXPECT_EQ(reg::dma::kCrPlShift, 16U);
  EXPECT_EQ(reg::dma::kCrChselShift, 25U);
}

TEST(Stm32f407Registers, WaveformClocksAndTrigger) {
  EXPECT_EQ(reg::rcc::kAhb1Dma2, 1U << 22U);
  EXPECT_EQ(reg::rcc::kApb1Tim3, 1U << 1U);
  EXPECT_EQ(reg::rcc::kApb2Adc2, 1U << 9U);
  EXPECT_EQ(reg::tim::kMmsUpdate, 2U);  // MMS 010
  EXPECT_EQ(reg::dbgmcu::kTim3Stop, 1U << 1U);
}

TEST(Stm32f407Registers, BitPositions) {
  EXPECT_EQ(reg::rcc::kCrHserdy, 1U << 17U);
  EXPECT_EQ(reg::rcc::kCrPllon, 1U << 24U);
  EXPECT_EQ(reg::rcc::kCrPllrdy, 1U << 25U);
  EXPECT_EQ(reg::rcc::kCfgrBusDividersMask, 0xFCF0U);  // HPRE [7:4], PPRE1/2 [15:10]
  EXPECT_EQ(reg::rcc::kCsrRmvf, 1U << 24U);
  EXPECT_EQ(reg::rcc::kCsrPorrstf, 1U << 27U);
  EXPECT_EQ(reg::rcc::kCsrIwdgrstf, 1U << 29U);
  EXPECT_EQ(reg::rcc::kCsrLpwrrstf, 1U << 31U);
  EXPECT_EQ(reg::flash::kSrBsy, 1U << 16U);
  EXPECT_EQ(reg::flash::kCrStrt, 1U << 16U);
  EXPECT_EQ(reg::flash::kCrLock, 1U << 31U);
  EXPECT_EQ(reg::flash::kKey1, 0x45670123U);
  EXPECT_EQ(reg::flash::kKey2, 0xCDEF89ABU);
  EXPECT_EQ(reg::usart::kSrFe, 1U << 1U);
  EXPECT_EQ(reg::usart::kSrNf, 1U << 2U);
  EXPECT_EQ(reg::usart::kSrOre, 1U << 3U);
  EXPECT_EQ(reg::usart::kSrRxne, 1U << 5U);
  EXPECT_EQ(reg::usart::kSrTxe, 1U << 7U);
  EXPECT_EQ(reg::iwdg::kKeyReload, 0xAAAAU);
  EXPECT_EQ(reg::iwdg::kKeyUnlock, 0x5555U);
  EXPECT_EQ(reg::iwdg::kKeyStart, 0xCCCCU);
  EXPECT_EQ(reg::iwdg::kSrRvu, 1U << 1U);
  EXPECT_EQ(reg::adc::kJsqrJlShift, 20U);
  EXPECT_EQ(reg::adc::kCr2JextenShift, 20U);
}

TEST(Stm32f407Registers, InterruptNumbers) {
  // RM0090 table 61.
  EXPECT_EQ(kTim2Irq, 28U);
  EXPECT_EQ(kUsart2Irq, 38U);
  EXPECT_EQ(kTim5Irq, 50U);
  EXPECT_EQ(kTim7Irq, 55U);
  EXPECT_EQ(kIrqCount, 82U);  // FPU, 81, is the last
}

TEST(Stm32f407Adc, InjectedSequenceOfThree) {
  // JL = 2; channels 10, 11, 12 in JSQ2 [9:5], JSQ3 [14:10], JSQ4 [19:15].
  const std::uint8_t channels[] = {10U, 11U, 12U};
  const hal::Result<std::uint32_t> jsqr = adc_jsqr(channels, 3U);
  ASSERT_TRUE(jsqr.ok());
  EXPECT_EQ(jsqr.value, 0x00262D40U);
  // The board's order: saw current, tachometer, armature current.
  const std::uint8_t board[] = {kSawCurrentInput.channel, kTachometerInput.channel,
                                kArmatureCurrentInput.channel};
  EXPECT_EQ(adc_jsqr(board, 3U).value, 0x00262D40U);
}

TEST(Stm32f407Adc, InjectedSequenceLengths) {
  const std::uint8_t channels[] = {18U, 0U, 5U, 1U};
  EXPECT_EQ(adc_jsqr(channels, 1U).value, 18U << 15U);  // JL = 0, JSQ4 only
  // Four: JSQ1..JSQ4 = 18, 0, 5, 1 and JL = 3.
  EXPECT_EQ(adc_jsqr(channels, 4U).value, 0x00309412U);
}

TEST(Stm32f407Adc, InjectedSequenceRefusals) {
  const std::uint8_t channels[] = {1U, 2U, 3U, 4U, 5U};
  EXPECT_FALSE(adc_jsqr(channels, 0U).ok());
  EXPECT_FALSE(adc_jsqr(channels, 5U).ok());
  EXPECT_FALSE(adc_jsqr(nullptr, 1U).ok());
  const std::uint8_t too_high[] = {10U, 19U};
  EXPECT_FALSE(adc_jsqr(too_high, 2U).ok());
}

TEST(Stm32f407Adc, RegularSequenceOfTwo) {
  // L = 1; SQ1 = 13 in SQR3 [4:0], SQ2 = 14 in [9:5].
  const std::uint8_t channels[] = {13U, 14U};
  const hal::Result<AdcRegularSequence> s = adc_regular_sequence(channels, 2U);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value.sqr1, 0x00100000U);
  EXPECT_EQ(s.value.sqr2, 0U);
  EXPECT_EQ(s.value.sqr3, 0x000001CDU);
}

TEST(Stm32f407Adc, RegularSequenceOfSixteen) {
  // Channel r - 1 at rank r: SQ1..SQ6 in SQR3, SQ7..SQ12 in SQR2, SQ13..SQ16 in SQR1
  // [19:0] under L = 15.
  std::uint8_t channels[16] = {};
  for (std::uint8_t i = 0U; i < 16U; ++i) {
    channels[i] = i;
  }
  const hal::Result<AdcRegularSequence> s = adc_regular_sequence(channels, 16U);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value.sqr3, 0x0A418820U);  // 0, 1, 2, 3, 4, 5
  EXPECT_EQ(s.value.sqr2, 0x16A4A0E6U);  // 6, 7, 8, 9, 10, 11
  EXPECT_EQ(s.value.sqr1, 0x00F7B9ACU);  // 12, 13, 14, 15 and L = 15
  // Seven: rank 7 is the first of SQR2.
  const hal::Result<AdcRegularSequence> seven = adc_regular_sequence(channels, 7U);
  EXPECT_EQ(seven.value.sqr1, 6U << 20U);
  EXPECT_EQ(seven.value.sqr2, 6U);
}

TEST(Stm32f407Adc, RegularSequenceRefusals) {
  const std::uint8_t channels[17] = {};
  EXPECT_FALSE(adc_regular_sequence(channels, 0U).ok());
  EXPECT_FALSE(adc_regular_sequence(channels, 17U).ok());
  EXPECT_TRUE(adc_regular_sequence(channels, 16U).ok());
  EXPECT_FALSE(adc_regular_sequence(nullptr, 1U).ok());
  const std::uint8_t too_high[] = {18U, 19U};
  EXPECT_TRUE(adc_regular_sequence(too_high, 1U).ok());
  EXPECT_FALSE(adc_regular_sequence(too_high, 2U).ok());
}

TEST(Stm32f407Adc, SampleTimeFields) {
  // Code 2 (28 cycles) for channels 10, 11, 12: SMPR1 bits [2:0], [5:3], [8:6].
  hal::Result<AdcSampleTimes> t{{0U, 0U}, hal::Status::ok};
  for (std::uint32_t channel = 10U; channel <= 12U; ++channel) {
    t = adc_with_sample_time(t.value, channel, 2U);
    ASSERT_TRUE(t.ok());
  }
  EXPECT_EQ(t.value.smpr1, 0x00000092U);
  EXPECT_EQ(t.value.smpr2, 0U);
  // Channel 5 in SMPR2 [17:15], channel 18 in SMPR1 [26:24]; the rest kept.
  t = adc_with_sample_time(t.value, 5U, 7U);
  EXPECT_EQ(t.value.smpr2, 0x00038000U);
  t = adc_with_sample_time(t.value, 18U, 1U);
  EXPECT_EQ(t.value.smpr1, 0x01000092U);
  // A field is replaced, not ORed into.
  t = adc_with_sample_time(t.value, 11U, 4U);
  EXPECT_EQ(t.value.smpr1, 0x010000A2U);
}

TEST(Stm32f407Adc, SampleTimeRefusals) {
  const AdcSampleTimes before{0x12U, 0x34U};
  const hal::Result<AdcSampleTimes> channel = adc_with_sample_time(before, 19U, 2U);
  EXPECT_FALSE(channel.ok());
  EXPECT_EQ(channel.value.smpr1, 0x12U);
  EXPECT_EQ(channel.value.smpr2, 0x34U);
  EXPECT_FALSE(adc_with_sample_time(before, 3U, 8U).ok());
}

}  // namespace

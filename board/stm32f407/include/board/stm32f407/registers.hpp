// The STM32F407 registers the drivers use: addresses and bits from RM0090 (the memory
// map of section 2.3 and each peripheral's register description). Constants only, so
// the map compiles on the host too; the drivers access it through board/cortex_m/mmio.hpp.
#pragma once

#include <cstdint>

#include "board/cortex_m/mmio.hpp"

namespace board::stm32f407::reg {

using cortex_m::Address;

constexpr std::uint32_t bit(unsigned n) {
  return 1U << n;
}

// --- RCC (RM0090 7.3) -------------------------------------------------------------------
namespace rcc {
inline constexpr Address kBase = 0x40023800U;
inline constexpr Address kCr = kBase + 0x00U;
inline constexpr Address kPllcfgr = kBase + 0x04U;
inline constexpr Address kCfgr = kBase + 0x08U;
inline constexpr Address kAhb1enr = kBase + 0x30U;
inline constexpr Address kApb1enr = kBase + 0x40U;
inline constexpr Address kApb2enr = kBase + 0x44U;
inline constexpr Address kCsr = kBase + 0x74U;
inline constexpr std::uint32_t kCrHsion = bit(0U);
inline constexpr std::uint32_t kCrHsirdy = bit(1U);
inline constexpr std::uint32_t kCrHseon = bit(16U);
inline constexpr std::uint32_t kCrHserdy = bit(17U);
inline constexpr std::uint32_t kCrPllon = bit(24U);
inline constexpr std::uint32_t kCrPllrdy = bit(25U);
inline constexpr unsigned kCfgrSwShift = 0U;   // 00 HSI, 01 HSE, 10 PLL
inline constexpr unsigned kCfgrSwsShift = 2U;  // the clock actually in use
inline constexpr unsigned kCfgrHpreShift = 4U;
inline constexpr unsigned kCfgrPpre1Shift = 10U;
inline constexpr unsigned kCfgrPpre2Shift = 13U;
inline constexpr std::uint32_t kCfgrBusDividersMask = 0xFCF0U;  // HPRE, PPRE1, PPRE2
inline constexpr std::uint32_t kSwHsi = 0U;
inline constexpr std::uint32_t kSwPll = 2U;
inline constexpr std::uint32_t kAhb1Dma2 = bit(22U);
inline constexpr std::uint32_t kApb1Tim2 = bit(0U);
inline constexpr std::uint32_t kApb1Tim3 = bit(1U);
inline constexpr std::uint32_t kApb1Tim5 = bit(3U);
inline constexpr std::uint32_t kApb1Usart2 = bit(17U);
inline constexpr std::uint32_t kApb1Pwr = bit(28U);
inline constexpr std::uint32_t kApb1Dac = bit(29U);
inline constexpr std::uint32_t kApb2Adc1 = bit(8U);
inline constexpr std::uint32_t kApb2Adc2 = bit(9U);
inline constexpr std::uint32_t kCsrLsion = bit(0U);
inline constexpr std::uint32_t kCsrRmvf = bit(24U);
inline constexpr std::uint32_t kCsrBorrstf = bit(25U);
inline constexpr std::uint32_t kCsrPinrstf = bit(26U);
inline constexpr std::uint32_t kCsrPorrstf = bit(27U);
inline constexpr std::uint32_t kCsrSftrstf = bit(28U);
inline constexpr std::uint32_t kCsrIwdgrstf = bit(29U);
inline constexpr std::uint32_t kCsrWwdgrstf = bit(30U);
inline constexpr std::uint32_t kCsrLpwrrstf = bit(31U);
}  // namespace rcc

// --- Power control: voltage scale 1 for 168 MHz (RM0090 5.4.1) ----------------------
namespace pwr {
inline constexpr Address kCr = 0x40007000U;
inline constexpr std::uint32_t kCrVos = bit(14U);
}  // namespace pwr

// --- Flash interface (RM0090 3.9) ---------------------------------------------------
namespace flash {
inline constexpr Address kBase = 0x40023C00U;
inline constexpr Address kAcr = kBase + 0x00U;
inline constexpr Address kKeyr = kBase + 0x04U;
inline constexpr Address kSr = kBase + 0x0CU;
inline constexpr Address kCr = kBase + 0x10U;
inline constexpr std::uint32_t kAcrLatencyMask = 0x7U;
inline constexpr std::uint32_t kAcrPrften = bit(8U);
inline constexpr std::uint32_t kAcrIcen = bit(9U);
inline constexpr std::uint32_t kAcrDcen = bit(10U);
inline constexpr std::uint32_t kAcrDcrst = bit(12U);  // writable only with the D-cache off
inline constexpr std::uint32_t kKey1 = 0x45670123U;
inline constexpr std::uint32_t kKey2 = 0xCDEF89ABU;
inline constexpr std::uint32_t kSrEop = bit(0U);
inline constexpr std::uint32_t kSrOperr = bit(1U);
inline constexpr std::uint32_t kSrWrperr = bit(4U);
inline constexpr std::uint32_t kSrPgaerr = bit(5U);
inline constexpr std::uint32_t kSrPgperr = bit(6U);
inline constexpr std::uint32_t kSrPgserr = bit(7U);
inline constexpr std::uint32_t kSrBsy = bit(16U);
inline constexpr std::uint32_t kSrErrors = kSrOperr | kSrWrperr | kSrPgaerr | kSrPgperr | kSrPgserr;
inline constexpr std::uint32_t kCrPg = bit(0U);
inline constexpr std::uint32_t kCrSer = bit(1U);
inline constexpr unsigned kCrSnbShift = 3U;
inline constexpr unsigned kCrPsizeShift = 8U;
inline constexpr std::uint32_t kPsizeX32 = 2U;  // word writes, 2.7-3.6 V
inline constexpr std::uint32_t kCrStrt = bit(16U);
inline constexpr std::uint32_t kCrLock = bit(31U);
}  // namespace flash

// --- GPIO (RM0090 8.4): ports A..E, 0x400 apart on AHB1 -----------------------------
namespace gpio {
inline constexpr Address kPortA = 0x40020000U;
inline constexpr Address kPortStride = 0x400U;
inline constexpr Address kModer = 0x00U;
inline constexpr Address kOtyper = 0x04U;
inline constexpr Address kOspeedr = 0x08U;
inline constexpr Address kPupdr = 0x0CU;
inline constexpr Address kIdr = 0x10U;
inline constexpr Address kBsrr = 0x18U;
inline constexpr Address kAfrl = 0x20U;
inline constexpr Address kAfrh = 0x24U;
inline constexpr std::uint32_t kModeInput = 0U;
inline constexpr std::uint32_t kModeOutput = 1U;
inline constexpr std::uint32_t kModeAlternate = 2U;
inline constexpr std::uint32_t kModeAnalog = 3U;
inline constexpr std::uint32_t kPullDown = 2U;
inline constexpr std::uint32_t kPullUp = 1U;
inline constexpr std::uint32_t kSpeedLow = 0U;
inline constexpr std::uint32_t kSpeedMedium = 1U;
}  // namespace gpio

// --- General-purpose timers TIM2..TIM5 (RM0090 18.4) --------------------------------
namespace tim {
inline constexpr Address kTim2 = 0x40000000U;
inline constexpr Address kTim3 = 0x40000400U;
inline constexpr Address kTim5 = 0x40000C00U;
inline constexpr Address kCr1 = 0x00U;
inline constexpr Address kCr2 = 0x04U;
inline constexpr Address kDier = 0x0CU;
inline constexpr Address kSr = 0x10U;
inline constexpr Address kEgr = 0x14U;
inline constexpr Address kCcmr1 = 0x18U;
inline constexpr Address kCnt = 0x24U;
inline constexpr Address kPsc = 0x28U;
inline constexpr Address kArr = 0x2CU;
inline constexpr Address kCcr1 = 0x34U;
inline constexpr std::uint32_t kCr1Cen = bit(0U);
inline constexpr std::uint32_t kCr1Urs = bit(2U);  // only overflow raises the update flag
inline constexpr std::uint32_t kCr1Arpe = bit(7U);
inline constexpr unsigned kCr2MmsShift = 4U;
inline constexpr std::uint32_t kMmsUpdate = 2U;  // TRGO = the update event
inline constexpr std::uint32_t kMmsOc1ref = 4U;  // TRGO = OC1REF
inline constexpr std::uint32_t kDierUie = bit(0U);
inline constexpr std::uint32_t kSrUif = bit(0U);
inline constexpr std::uint32_t kEgrUg = bit(0U);
inline constexpr unsigned kCcmr1Oc1mShift = 4U;
inline constexpr std::uint32_t kOcmPwm2 = 7U;  // OC1REF active once CNT >= CCR1
inline constexpr std::uint32_t kCcmr1Oc1pe = bit(3U);
}  // namespace tim

// --- ADC1 and the common registers (RM0090 13.13) -----------------------------------
namespace adc {
inline constexpr Address kAdc1 = 0x40012000U;
inline constexpr Address kSr = kAdc1 + 0x00U;
inline constexpr Address kCr1 = kAdc1 + 0x04U;
inline constexpr Address kCr2 = kAdc1 + 0x08U;
inline constexpr Address kSmpr1 = kAdc1 + 0x0CU;  // channels 10..18
inline constexpr Address kSmpr2 = kAdc1 + 0x10U;  // channels 0..9
inline constexpr Address kJsqr = kAdc1 + 0x38U;
inline constexpr Address kJdr1 = kAdc1 + 0x3CU;  // JDR2..4 follow, 4 bytes apart
inline constexpr Address kCcr = 0x40012300U + 0x04U;
inline constexpr std::uint32_t kSrJeoc = bit(2U);
inline constexpr std::uint32_t kCr1Scan = bit(8U);
inline constexpr std::uint32_t kCr2Adon = bit(0U);
inline constexpr unsigned kCr2JextselShift = 16U;
inline constexpr std::uint32_t kJextselTim2Trgo = 3U;
inline constexpr unsigned kCr2JextenShift = 20U;
inline constexpr std::uint32_t kJextenRising = 1U;
inline constexpr unsigned kJsqrJlShift = 20U;
inline constexpr unsigned kJsqrSlotBits = 5U;  // JSQ1 [4:0] .. JSQ4 [19:15]
inline constexpr unsigned kSmprBits = 3U;      // SMPx, ten channels to a register
inline constexpr std::uint32_t kMaxChannel = 18U;
inline constexpr unsigned kCcrAdcpreShift = 16U;
// The regular group, which the waveform converter (ADC2) uses.
inline constexpr std::uint32_t kSrOvr = bit(5U);
inline constexpr std::uint32_t kCr2Dma = bit(8U);
inline constexpr std::uint32_t kCr2Dds = bit(9U);  // DMA requests go on after the last item
inline constexpr unsigned kCr2ExtselShift = 24U;
inline constexpr std::uint32_t kExtselTim3Trgo = 8U;
inline constexpr unsigned kCr2ExtenShift = 28U;
inline constexpr std::uint32_t kExtenRising = 1U;
inline constexpr unsigned kSqr1LShift = 20U;     // L [23:20]: conversions less one
inline constexpr unsigned kSqrSlotBits = 5U;     // SQ1 [4:0] of SQR3 .. SQ16 [19:15] of SQR1
inline constexpr unsigned kSqrSlotsPerReg = 6U;  // SQR3: SQ1..6, SQR2: SQ7..12, SQR1: SQ13..16
inline constexpr std::uint32_t kMaxRegularChannels = 16U;
}  // namespace adc

// --- ADC2: ADC1's register layout, 0x100 on (RM0090 13.13, the ADC register map) ----
namespace adc2 {
inline constexpr Address kBase = 0x40012100U;
inline constexpr Address kSr = kBase + 0x00U;
inline constexpr Address kCr1 = kBase + 0x04U;
inline constexpr Address kCr2 = kBase + 0x08U;
inline constexpr Address kSmpr1 = kBase + 0x0CU;
inline constexpr Address kSmpr2 = kBase + 0x10U;
inline constexpr Address kSqr1 = kBase + 0x2CU;
inline constexpr Address kSqr2 = kBase + 0x30U;
inline constexpr Address kSqr3 = kBase + 0x34U;
inline constexpr Address kDr = kBase + 0x4CU;
}  // namespace adc2

// --- DMA2 (RM0090 10.5): eight streams, 0x18 apart from 0x10 -------------------------
namespace dma {
inline constexpr Address kDma2 = 0x40026400U;
inline constexpr Address kLisr = kDma2 + 0x00U;   // streams 0..3
inline constexpr Address kHisr = kDma2 + 0x04U;   // streams 4..7
inline constexpr Address kLifcr = kDma2 + 0x08U;  // write 1 to clear
inline constexpr Address kHifcr = kDma2 + 0x0CU;
inline constexpr unsigned kStreams = 8U;
constexpr Address stream(unsigned n) {
  return kDma2 + 0x10U + 0x18U * n;
}
inline constexpr Address kSxCr = 0x00U;
inline constexpr Address kSxNdtr = 0x04U;
inline constexpr Address kSxPar = 0x08U;
inline constexpr Address kSxM0ar = 0x0CU;
// A stream's five flags, in the same places in each six-bit group: streams 0 and 4 at
// bit 0, 1 and 5 at 6, 2 and 6 at 16, 3 and 7 at 22 (LISR/HISR, LIFCR/HIFCR alike).
constexpr unsigned flag_shift(unsigned n) {
  return 6U * (n % 2U) + 16U * ((n / 2U) % 2U);
}
constexpr Address status(unsigned n) {
  return n < 4U ? kLisr : kHisr;
}
constexpr Address flag_clear(unsigned n) {
  return n < 4U ? kLifcr : kHifcr;
}
inline constexpr std::uint32_t kFlagFe = bit(0U);   // FIFO error (not used: direct mode)
inline constexpr std::uint32_t kFlagDme = bit(2U);  // direct mode error: an item came too soon
inline constexpr std::uint32_t kFlagTe = bit(3U);   // transfer error: the stream stopped
inline constexpr std::uint32_t kFlagHt = bit(4U);   // half the items transferred
inline constexpr std::uint32_t kFlagTc = bit(5U);   // all of them (circular: the wrap)
inline constexpr std::uint32_t kFlagsAll = kFlagFe | kFlagDme | kFlagTe | kFlagHt | kFlagTc;
inline constexpr std::uint32_t kCrEn = bit(0U);
inline constexpr std::uint32_t kCrCirc = bit(8U);
inline constexpr std::uint32_t kCrMinc = bit(10U);
inline constexpr unsigned kCrPsizeShift = 11U;
inline constexpr unsigned kCrMsizeShift = 13U;
inline constexpr unsigned kCrPlShift = 16U;
inline constexpr unsigned kCrChselShift = 25U;
inline constexpr std::uint32_t kSizeHalfWord = 1U;
inline constexpr std::uint32_t kPriorityHigh = 2U;
inline constexpr std::uint32_t kMaxChannel = 7U;
inline constexpr std::uint32_t kMaxItems = 0xFFFFU;  // NDTR is 16 bits
}  // namespace dma

// --- DAC (RM0090 14.5) --------------------------------------------------------------
namespace dac {
inline constexpr Address kBase = 0x40007400U;
inline constexpr Address kCr = kBase + 0x00U;
inline constexpr Address kDhr12r1 = kBase + 0x08U;
inline constexpr Address kDor1 = kBase + 0x2CU;
inline constexpr std::uint32_t kCrEn1 = bit(0U);
}  // namespace dac

// --- USART2 (RM0090 30.6) -----------------------------------------------------------
namespace usart {
inline constexpr Address kUsart2 = 0x40004400U;
inline constexpr Address kSr = 0x00U;
inline constexpr Address kDr = 0x04U;
inline constexpr Address kBrr = 0x08U;
inline constexpr Address kCr1 = 0x0CU;
inline constexpr std::uint32_t kSrFe = bit(1U);
inline constexpr std::uint32_t kSrNf = bit(2U);
inline constexpr std::uint32_t kSrOre = bit(3U);
inline constexpr std::uint32_t kSrRxne = bit(5U);
inline constexpr std::uint32_t kSrTxe = bit(7U);
inline constexpr std::uint32_t kCr1Re = bit(2U);
inline constexpr std::uint32_t kCr1Te = bit(3U);
inline constexpr std::uint32_t kCr1Rxneie = bit(5U);
inline constexpr std::uint32_t kCr1Txeie = bit(7U);
inline constexpr std::uint32_t kCr1Ue = bit(13U);
}  // namespace usart

// --- Independent watchdog (RM0090 21.4) ---------------------------------------------
namespace iwdg {
inline constexpr Address kBase = 0x40003000U;
inline constexpr Address kKr = kBase + 0x00U;
inline constexpr Address kPr = kBase + 0x04U;
inline constexpr Address kRlr = kBase + 0x08U;
inline constexpr Address kSr = kBase + 0x0CU;
inline constexpr std::uint32_t kKeyReload = 0xAAAAU;
inline constexpr std::uint32_t kKeyUnlock = 0x5555U;
inline constexpr std::uint32_t kKeyStart = 0xCCCCU;
inline constexpr std::uint32_t kSrPvu = bit(0U);
inline constexpr std::uint32_t kSrRvu = bit(1U);
inline constexpr std::uint32_t kPrMask = 0x7U;
inline constexpr std::uint32_t kRlrMask = 0xFFFU;
}  // namespace iwdg

// --- Debug support: stop the watchdog while the core is halted (RM0090 38.16.4) -----
namespace dbgmcu {
inline constexpr Address kApb1Fz = 0xE0042008U;
inline constexpr std::uint32_t kTim2Stop = bit(0U);
inline constexpr std::uint32_t kTim3Stop = bit(1U);
inline constexpr std::uint32_t kTim5Stop = bit(3U);
inline constexpr std::uint32_t kIwdgStop = bit(12U);
}  // namespace dbgmcu

}  // namespace board::stm32f407::reg

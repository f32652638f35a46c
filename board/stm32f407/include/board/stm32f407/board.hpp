// The production controller board, STM32F407 (LQFP100) at 168 MHz: the one source of
// truth for its clock tree, pins and polarities, analog scaling, loop timing, priorities
// and flash layout. The drivers, the composition root, the linker-script checks and the
// host tests all read these constants. Polarities and scaling match board/sim/board.hpp,
// which the bench wires the virtual sawmill to.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/clock_math.hpp"
#include "board/stm32f407/flash_layout.hpp"
#include "hal/analog.hpp"
#include "hal/digital.hpp"
#include "hal/time.hpp"

namespace board::stm32f407 {

// --- Clock tree ---------------------------------------------------------------------
inline constexpr std::uint32_t kHseHz = 8000000U;   // crystal
inline constexpr std::uint32_t kHsiHz = 16000000U;  // internal RC, the reset clock
// M = 4: a 2 MHz VCO input, the top of RM0090's 1..2 MHz range, which it recommends
// to limit the PLL's jitter; N = 168 gives the 336 MHz VCO, P = 2 and Q = 7 divide it.
inline constexpr PllConfig kPll{4U, 168U, 2U, 7U};
inline constexpr PllClocks kPllClocks = pll_clocks(kHseHz, kPll);
inline constexpr std::uint32_t kSysclkHz = kPllClocks.sysclk_hz;
inline constexpr std::uint32_t kAhbDivider = 1U;
inline constexpr std::uint32_t kApb1Divider = 4U;  // APB1 at most 42 MHz
inline constexpr std::uint32_t kApb2Divider = 2U;  // APB2 at most 84 MHz
inline constexpr std::uint32_t kAhbHz = kSysclkHz / kAhbDivider;
inline constexpr std::uint32_t kApb1Hz = kAhbHz / kApb1Divider;
inline constexpr std::uint32_t kApb2Hz = kAhbHz / kApb2Divider;
inline constexpr std::uint32_t kApb1TimerHz = timer_clock_hz(kApb1Hz, kApb1Divider);
inline constexpr std::uint32_t kFlashWaitStates = flash_wait_states(kAhbHz);  // at 3.3 V
static_assert(pll_valid(kHseHz, kPll), "PLL within RM0090's limits");
static_assert(kSysclkHz == 168000000U && kPllClocks.usb_hz == 48000000U);
static_assert(kApb1Hz == 42000000U && kApb2Hz == 84000000U && kApb1TimerHz == 84000000U);
static_assert(kFlashWaitStates == 5U, "5 WS at 168 MHz, 2.7-3.6 V");
// How long each ready flag may take (HSE start-up is crystal-dependent, ~2 ms typical),
// waited for in polls of the 16 MHz HSI the chip runs on until the switch.
inline constexpr std::uint32_t kHseStartupBudgetUs = 100000U;
inline constexpr std::uint32_t kPllLockBudgetUs = 10000U;
inline constexpr std::uint32_t kClockSwitchBudgetUs = 1000U;

// --- Loops and priorities -------------------------------------------------------------
inline constexpr hal::Duration kSpeedLoopPeriod = hal::Duration::milliseconds(5);
inline constexpr hal::Duration kLoadLoopPeriod = hal::Duration::milliseconds(40);
inline constexpr std::uint32_t kLoadLoopDivider = 8U;
static_assert(kLoadLoopPeriod == kLoadLoopDivider * kSpeedLoopPeriod,
              "the 40 ms loop is every 8th 5 ms tick");
// TIM2 ticks at 1 MHz, so every loop quantity is in whole microseconds.
inline constexpr std::uint32_t kLoopTimerTickHz = 1000000U;
// The ADC converts this long before each 5 ms tick, so the tick reads a fresh sample.
inline constexpr std::uint32_t kAdcLeadUs = 50U;
// NVIC priorities, upper nibble (4 bits implemented); lower preempts. The clock's wrap
// and the link's one-byte receive register cannot wait for a loop; the 5 ms loop
// preempts the 40 ms one, which is a software-pended interrupt (TIM7's vector).
inline constexpr std::uint8_t kClockWrapPriority = 0x00U;
inline constexpr std::uint8_t kLinkPriority = 0x10U;
inline constexpr std::uint8_t kSpeedLoopPriority = 0x20U;
inline constexpr std::uint8_t kLoadLoopPriority = 0x30U;
// The firmware counts a 40 ms tick as an overrun only once it has taken half its period
// (firmware/src/load_loop.cpp): a tick may end this late and still service the watchdog.
inline constexpr hal::Duration kLoadTickOverrunAfter =
    hal::Duration::microseconds(kLoadLoopPeriod.count_us() / 2);
inline constexpr unsigned kIrqCount = 82U;   // RM0090 table 61, FPU = 81 is the last
inline constexpr unsigned kTim2Irq = 28U;    // speed loop
inline constexpr unsigned kUsart2Irq = 38U;  // operator link
inline constexpr unsigned kTim5Irq = 50U;    // free-running clock wrap
inline constexpr unsigned kTim7Irq = 55U;    // load loop, pended by software; TIM7 stays off

// --- Pins -----------------------------------------------------------------------------
enum class Port : std::uint8_t { a, b, c, d, e };
struct Pin {
  Port port;
  std::uint8_t number;  // 0..15
  hal::Polarity polarity;
};

// Opto-isolated outputs on port D. The pins are floating inputs until the firmware
// configures them; the opto drivers' pull-downs keep them off meanwhile. Drive and select
// are energised to act, so a reset leaves the drive off with the analog backup selected;
// the alarm lamp is lit when de-energised, so a dead controller shows an alarm.
inline constexpr Pin kDriveForwardPin{Port::d, 8U, hal::Polarity::active_high};
inline constexpr Pin kDriveReversePin{Port::d, 9U, hal::Polarity::active_high};
inline constexpr Pin kComputerSelectPin{Port::d, 10U, hal::Polarity::active_high};
inline constexpr Pin kAlarmPin{Port::d, 11U, hal::Polarity::active_low};

// Opto-isolated inputs on port E, with the pull-down on: a lit opto reads high, a dead
// opto stage or broken wire reads low. Safety contacts are normally closed and read
// active-low, so a broken wire reads as tripped.
inline constexpr Pin kEmergencyStopPin{Port::e, 0U, hal::Polarity::active_low};
inline constexpr Pin kDriveReadyPin{Port::e, 1U, hal::Polarity::active_high};
inline constexpr Pin kAtLoadingPin{Port::e, 2U, hal::Polarity::active_high};
inline constexpr Pin kAtEntryPin{Port::e, 3U, hal::Polarity::active_high};
inline constexpr Pin kLogFacePin{Port::e, 4U, hal::Polarity::active_high};
inline constexpr Pin kTailPin{Port::e, 5U, hal::Polarity::active_high};
inline constexpr Pin kForwardLimitPin{Port::e, 6U, hal::Polarity::active_low};
inline constexpr Pin kReverseLimitPin{Port::e, 7U, hal::Polarity::active_low};

// --- Analog ---------------------------------------------------------------------------
inline constexpr hal::Counts kConverterMaxCounts = 4095;  // 12-bit ADC and DAC

struct AnalogPin {
  Pin pin;               // polarity unused
  std::uint8_t channel;  // ADC channel (the x of ADC123_INx or ADC12_INx), or DAC channel
  hal::AnalogScaling scaling;
};
// ADC1 injected group, converted in this order into JDR1..JDR3. The 0..3.3 V inputs come
// through the signal-conditioning stage, whose 10 kOhm anti-alias resistor is the source.
inline constexpr AnalogPin kSawCurrentInput{
    {Port::c, 0U, hal::Polarity::active_high},
    10U,
    hal::unipolar(150.0F, kConverterMaxCounts)};  // 0..150 A, 36.6 mA per count
inline constexpr AnalogPin kTachometerInput{
    {Port::c, 1U, hal::Polarity::active_high},
    11U,
    hal::bipolar(2000.0F, kConverterMaxCounts)};  // +-2000 rpm
inline constexpr AnalogPin kArmatureCurrentInput{
    {Port::c, 2U, hal::Polarity::active_high},
    12U,
    hal::bipolar(100.0F, kConverterMaxCounts)};  // +-100 A
// DAC channel 1 on PA4 (fixed by the chip): the current reference, +-100 A. At reset the
// DAC is off; the select relay, de-energised, keeps the reference off the drive. The
// driver writes mid-scale (0 A) before enabling the channel.
//
// The output buffer (on: it drives the isolation amplifier) is linear only from 0.2 V to
// VDDA - 0.2 V (DS8626, DAC characteristics): codes 248 .. 3847 at VDDA = 3.3 V, about
// -87.9 .. +87.8 A. Beyond them the pin saturates, so the drive gets less than commanded.
// The default armature_current_limit_a (80 A) is inside; the parameter accepts up to
// 100 A, which this board delivers only up to about +-88 A. The firmware's limits are
// left as they are (the simulated board has no such range).
inline constexpr AnalogPin kDriveReferenceOutput{
    {Port::a, 4U, hal::Polarity::active_high}, 1U, hal::bipolar(100.0F, kConverterMaxCounts)};
inline constexpr std::uint32_t kVddaMv = 3300U;
inline constexpr std::uint32_t kDacBufferHeadroomMv = 200U;
// The codes nearest to the two ends of the buffer's linear range.
inline constexpr hal::Counts kDacLinearMinCounts =
    static_cast<hal::Counts>((kDacBufferHeadroomMv * kConverterMaxCounts + kVddaMv / 2U) / kVddaMv);
inline constexpr hal::Counts kDacLinearMaxCounts = static_cast<hal::Counts>(
    ((kVddaMv - kDacBufferHeadroomMv) * kConverterMaxCounts + kVddaMv / 2U) / kVddaMv);
static_assert(kDacLinearMinCounts == 248U && kDacLinearMaxCounts == 3847U);
inline constexpr std::uint32_t kAnalogSourceOhm = 10000U;
inline constexpr std::uint32_t kAdcDivider = adc_prescaler(kApb2Hz);
inline constexpr std::uint32_t kAdcHz = kApb2Hz / kAdcDivider;
inline constexpr hal::Result<std::uint32_t> kAdcSample = adc_sample_code(kAdcHz, kAnalogSourceOhm);
static_assert(kAdcDivider == 4U && kAdcHz == 21000000U, "ADCCLK 21 MHz, under 36 MHz");
static_assert(kAdcSample.ok(), "a sample time long enough for the source");
static_assert(adc_sequence_ns(kAdcHz, kAdcSample.value, 3U) < kAdcLeadUs * 1000U,
              "the three conversions finish before the tick reads them");

// --- Waveform converter: ADC2's regular group, triggered by TIM3, DMA2 into a ring ----
// The saw motor's phase current (CT and burden) and phase voltage (divider), through the
// same 10 kOhm anti-alias stage as the other inputs, converted as a pair at 2 kHz: 40
// pairs a 50 Hz cycle. Ranges as the simulated board's: +-300 A and +-700 V peak (the
// 381 V phase's peak is 539 V).
inline constexpr AnalogPin kPhaseCurrentInput{{Port::c, 3U, hal::Polarity::active_high},
                                              13U,  // ADC123_IN13, rank 1
                                              hal::bipolar(300.0F, kConverterMaxCounts)};
inline constexpr AnalogPin kPhaseVoltageInput{{Port::c, 4U, hal::Polarity::active_high},
                                              14U,  // ADC12_IN14, rank 2
                                              hal::bipolar(700.0F, kConverterMaxCounts)};
inline constexpr std::uint32_t kWaveformRateHz = 2000U;
inline constexpr hal::Duration kWaveformPeriod =
    hal::Duration::microseconds(1000000 / static_cast<std::int64_t>(kWaveformRateHz));
static_assert(kWaveformPeriod * kWaveformRateHz == hal::Duration::seconds(1),
              "the period is whole microseconds");
// 64 pairs: 32 ms of samples, drained by every 5 ms tick (10 pairs a tick). Reads may be
// up to 15 ms apart without a false overrun: beyond half a ring the DMA's half- and
// full-transfer flags no longer tell one pass of the writer from two (waveform_ring.hpp).
inline constexpr std::uint32_t kWaveformRingPairs = 64U;
// TIM3 (APB1, 84 MHz, 16 bits) counts at the timer clock, PSC 0, ARR 41999: exactly
// 500 us. Its update event is TRGO, which starts the pair's conversions.
inline constexpr hal::Result<TimerSetting> kWaveformTimer =
    periodic_timer(kApb1TimerHz, kApb1TimerHz, kWaveformPeriod.count_us(), 16U);
static_assert(kWaveformTimer.ok() && kWaveformTimer.value.psc == 0U &&
              kWaveformTimer.value.arr == 41999U);
static_assert(timer_period_ns(kApb1TimerHz, kWaveformTimer.value) == 500000U);
// RM0090 table 43: ADC2's requests are DMA2 channel 1, on stream 2 or 3.
inline constexpr unsigned kWaveformDmaStream = 2U;
inline constexpr std::uint32_t kWaveformDmaChannel = 1U;
// ADC2 converts the two in turn, so the voltage is sampled one conversion (1.9 us) after
// the current: 0.03 degrees of a 50 Hz cycle, 0.2 % of the active current at the idling
// saw's 0.3 power factor. The pair takes 3.8 us, under 1 % of the period.
static_assert(adc_sequence_ns(kAdcHz, kAdcSample.value, 1U) < 2000U);
static_assert(adc_sequence_ns(kAdcHz, kAdcSample.value, 2U) <
              static_cast<std::uint32_t>(kWaveformPeriod.count_us()) * 1000U / 100U);

// --- Operator link: USART2, TX PA2, RX PA3, alternate function 7 --------------------
inline constexpr Pin kLinkTxPin{Port::a, 2U, hal::Polarity::active_high};
inline constexpr Pin kLinkRxPin{Port::a, 3U, hal::Polarity::active_high};
inline constexpr std::uint32_t kLinkAlternateFunction = 7U;
inline constexpr std::uint32_t kOperatorLinkBaud = 115200U;  // telemetry needs ~18 kbit/s
inline constexpr hal::Result<BaudSetting> kLinkBaud = usart_baud(kApb1Hz, kOperatorLinkBaud);
static_assert(kLinkBaud.ok() && kLinkBaud.value.error_ppm < 10000 &&
              kLinkBaud.value.error_ppm > -10000);
// After a clock-tree failure the chip runs on the HSI with every bus at /1 (clock_tree.hpp):
// the boot line still goes out at the right rate.
inline constexpr hal::Result<BaudSetting> kLinkBaudOnHsi = usart_baud(kHsiHz, kOperatorLinkBaud);
static_assert(kLinkBaudOnHsi.ok() && kLinkBaudOnHsi.value.error_ppm < 10000 &&
              kLinkBaudOnHsi.value.error_ppm > -10000);
// A blocking write waits at most this long for room for each byte (two byte times).
inline constexpr std::uint32_t kLinkByteBudgetUs = 2U * 10U * kHzPerMhz / kOperatorLinkBaud + 1U;
inline constexpr std::size_t kLinkRxRingBytes = 256;  // 22 ms of bytes at full rate
inline constexpr std::size_t kLinkTxRingBytes = 512;  // a few lines; the firmware keeps the rest

// Every pin the board uses, to check that none is used twice.
inline constexpr Pin kUsedPins[] = {
    kDriveForwardPin,
    kDriveReversePin,
    kComputerSelectPin,
    kAlarmPin,
    kEmergencyStopPin,
    kDriveReadyPin,
    kAtLoadingPin,
    kAtEntryPin,
    kLogFacePin,
    kTailPin,
    kForwardLimitPin,
    kReverseLimitPin,
    kSawCurrentInput.pin,
    kTachometerInput.pin,
    kArmatureCurrentInput.pin,
    kPhaseCurrentInput.pin,
    kPhaseVoltageInput.pin,
    kDriveReferenceOutput.pin,
    kLinkTxPin,
    kLinkRxPin,
    {Port::a, 13U, hal::Polarity::active_high},  // SWDIO: the debugger's
    {Port::a, 14U, hal::Polarity::active_high},  // SWCLK
};
template <std::size_t N>
constexpr bool pins_distinct(const Pin (&pins)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1U; j < N; ++j) {
      if (pins[i].port == pins[j].port && pins[i].number == pins[j].number) {
        return false;
      }
    }
  }
  return true;
}
static_assert(pins_distinct(kUsedPins), "no pin is used twice");

// --- Watchdog: IWDG on the LSI (DS8626: 17..47 kHz, 32 kHz typical) -------------------
inline constexpr std::uint32_t kLsiHz = 32000U;
inline constexpr std::uint32_t kLsiMinHz = 17000U;
inline constexpr std::uint32_t kLsiMaxHz = 47000U;
inline constexpr hal::Duration kWatchdogTimeout = hal::Duration::milliseconds(100);
// Held while a parameter sector is erased: the erase stalls every fetch from flash, the
// loops included, for up to kFlashEraseBudget; even a fast LSI must outlast it.
inline constexpr hal::Duration kWatchdogEraseTimeout = hal::Duration::seconds(2);

// --- Flash: parameter store in sectors 1 and 2 ----------------------------------------
// Sector 0 holds only the vector table (the chip boots from 0x08000000); the code starts
// at sector 3 (stm32f407.ld), so an erase never touches the image.
inline constexpr StoreWindow kParameterWindow{1U, 2U};
inline constexpr std::uint32_t kBootRegionBytes = flash_sector_bytes(0U);
inline constexpr std::uint32_t kCodeBase = flash_sector_base(3U);
static_assert(kParameterWindow.valid() && kParameterWindow.base() == 0x08004000U &&
              kParameterWindow.sector_bytes() == 16U * 1024U);
static_assert(kParameterWindow.end() == kCodeBase && kCodeBase == 0x0800C000U);
// DS8626, x32 parallelism: 16 KiB sector erase 250 ms typ, 500 ms max; word 16 us typ,
// 100 us max. The waits are bounded at twice and ten times that.
inline constexpr hal::Duration kFlashEraseBudget = hal::Duration::milliseconds(1000);
inline constexpr hal::Duration kFlashWordBudget = hal::Duration::milliseconds(1);
static_assert(iwdg_timeout_us(iwdg_setting(kWatchdogEraseTimeout.count_us(), kLsiHz).value,
                              kLsiMaxHz) > kFlashEraseBudget.count_us());

}  // namespace board::stm32f407

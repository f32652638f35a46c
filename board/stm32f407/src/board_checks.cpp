// Compile-time checks of the board file that need more than one header, built on every
// preset: on the host this is the logic library the tests link, on the target it makes
// sure the drivers and the checks agree.
#include "board/stm32f407/board.hpp"
#include "board/stm32f407/waveform_ring.hpp"

namespace board::stm32f407 {
namespace {

// The 5 ms loop timer: 1 MHz ticks, exactly 5000 of them.
constexpr hal::Result<TimerSetting> kSpeedTimer =
    periodic_timer(kApb1TimerHz, kLoopTimerTickHz, kSpeedLoopPeriod.count_us(), 32U);
static_assert(kSpeedTimer.ok() && kSpeedTimer.value.psc == 83U && kSpeedTimer.value.arr == 4999U);
static_assert(timer_period_ns(kApb1TimerHz, kSpeedTimer.value) == 5000000U);

// The watchdog: 100 ms at the typical LSI. The 40 ms tick services it at its end, and a
// tick counts as an overrun (which stops the servicing) only once it has run 20 ms, so
// two services may be 40 + 20 ms apart, and one 5 ms period more for the 5 ms loop's
// preemption of the late tick. Even at the datasheet's fastest LSI (47 kHz: 68 ms) the
// watchdog outlasts those 65 ms.
constexpr hal::Result<WatchdogSetting> kWatchdog =
    iwdg_setting(kWatchdogTimeout.count_us(), kLsiHz);
static_assert(kWatchdog.ok() && iwdg_timeout_us(kWatchdog.value, kLsiHz) == 100000);
static_assert(iwdg_timeout_us(kWatchdog.value, kLsiMaxHz) >
              (kLoadLoopPeriod + kLoadTickOverrunAfter + kSpeedLoopPeriod).count_us());

// The store's window: two equal sectors, clear of the boot sector and of the code.
static_assert(!kParameterWindow.overlaps(kFlashBase, kBootRegionBytes));
static_assert(!kParameterWindow.overlaps(kCodeBase, kFlashBytes - (kCodeBase - kFlashBase)));

// The waveform ring: a read every 5 ms finds the writer 10 pairs on, well under the half
// ring less one (31 pairs) within which the overrun rule never reports one falsely
// (waveform_ring.hpp).
static_assert(kSpeedLoopPeriod / kWaveformPeriod == 10);
static_assert(kSpeedLoopPeriod / kWaveformPeriod <
              static_cast<std::int64_t>(kWaveformRingPairs / 2U - 1U));

}  // namespace
}  // namespace board::stm32f407

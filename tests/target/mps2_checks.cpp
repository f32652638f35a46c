// The timer-driven image's self-checks (board/mps2-an386/src/mps2_checks.hpp): only in the
// check images, which are target tests.
#include "mps2_checks.hpp"

#if SAW_MPS2_CHECK != 0

#include <cstdio>

namespace board::mps2::checks {
namespace {

constexpr std::uint64_t kTicksPerUs = kSystemClockHz / 1'000'000U;
constexpr std::uint32_t kSpeedTicksToCheck = 400;  // 2 s of 5 ms ticks
constexpr std::uint32_t kHangAfterSpeedTicks = 200;
constexpr std::uint64_t kWatchdogBudgetUs = 100'000;  // the firmware's watchdog timeout

struct Interval {
  std::uint64_t last = 0;
  std::uint64_t min = ~0ULL;
  std::uint64_t max = 0;
  std::uint64_t sum = 0;
  std::uint32_t count = 0;  // fires; count - 1 intervals
  void add(std::uint64_t now) {
    if (count > 0U) {
      const std::uint64_t d = now - last;
      min = d < min ? d : min;
      max = d > max ? d : max;
      sum += d;
    }
    last = now;
    ++count;
  }
};

struct HangRecord {
  std::uint32_t marker;
  std::uint32_t hang_at_ticks_lo;
  std::uint32_t nmi_after_us;
  std::uint32_t outputs_after_nmi;  // the pins as the NMI handler left them
  std::uint32_t dac_after_nmi;
  std::uint32_t nmi_seen;
};
constexpr std::uint32_t kHangMarker = 0x4A4E4721U;

// NOLINTBEGIN(cppcoreguidelines-avoid-non-const-global-variables)
FreeRunningClock* probe_clock = nullptr;
PinImage* probe_pins = nullptr;
Interval speed_fires;
Interval load_fires;
[[gnu::section(".noinit")]] HangRecord hang;
// NOLINTEND(cppcoreguidelines-avoid-non-const-global-variables)

void report(const char* what, const Interval& i) {
  char line[160];
  const std::uint64_t n = i.count > 1U ? i.count - 1U : 1U;
  (void)std::snprintf(line, sizeof line, "%s: %lu periods, min %lu us, mean %lu us, max %lu us\n",
                      what, static_cast<unsigned long>(i.count - 1U),
                      static_cast<unsigned long>(i.min / kTicksPerUs),
                      static_cast<unsigned long>(i.sum / n / kTicksPerUs),
                      static_cast<unsigned long>(i.max / kTicksPerUs));
  cortex_m::semihosting::write(line);
}

bool within(const Interval& i, std::uint64_t period_us, std::uint64_t tolerance_us) {
  const std::uint64_t lo = (period_us - tolerance_us) * kTicksPerUs;
  const std::uint64_t hi = (period_us + tolerance_us) * kTicksPerUs;
  return i.count > 2U && i.min >= lo && i.max <= hi;
}

void hang_forever() {
  // The drive as the cut would have it: forward, computer selected, a current demanded.
  // The watchdog's NMI must take all of it away.
  probe_pins->output_levels = 0x05U;
  probe_pins->analog_out = 3000U;
  hang = {kHangMarker, static_cast<std::uint32_t>(probe_clock->ticks()), 0U, 0xFFU, 0U, 0U};
  for (;;) {
    asm volatile("" ::: "memory");
  }
}

void speed_probe() {
  speed_fires.add(probe_clock->ticks());
  if (kCheck == kHangSpeed && speed_fires.count == kHangAfterSpeedTicks) {
    hang_forever();
  }
}

void load_probe() {
  load_fires.add(probe_clock->ticks());
  if (kCheck == kHangLoad && speed_fires.count >= kHangAfterSpeedTicks) {
    hang_forever();
  }
}

}  // namespace

void at_boot(pil::ResetCause cause, const PinImage& pins) {
  const bool second_boot = hang.marker == kHangMarker;
  if (kCheck == kPeriods || (cause == pil::ResetCause::power_on && !second_boot)) {
    hang.marker = 0U;
    return;  // the first boot: the hang comes later
  }
  // After the reset: the cause must be the watchdog's, within its budget; the NMI must
  // have dropped every output and the demand; and this boot starts from reset levels.
  char line[200];
  (void)std::snprintf(line, sizeof line,
                      "after reset: cause %s, watchdog interrupt %lu us after the hang, "
                      "outputs 0x%lx and DAC %lu after it, 0x%x at boot\n",
                      name(cause), static_cast<unsigned long>(hang.nmi_after_us),
                      static_cast<unsigned long>(hang.outputs_after_nmi),
                      static_cast<unsigned long>(hang.dac_after_nmi),
                      static_cast<unsigned>(pins.output_levels));
  cortex_m::semihosting::write(line);
  const bool ok = cause == pil::ResetCause::watchdog && second_boot && hang.nmi_seen == 1U &&
                  hang.nmi_after_us <= kWatchdogBudgetUs && hang.outputs_after_nmi == 0U &&
                  hang.dac_after_nmi == kDriveReferenceZeroCounts && pins.output_levels == 0U;
  hang.marker = 0U;
  cortex_m::semihosting::exit(ok ? 0 : 1);
}

void install(CmsdkTimer& speed, CmsdkTimer& load, FreeRunningClock& clock, PinImage& pins) {
  probe_clock = &clock;
  probe_pins = &pins;
  speed.set_probe(speed_probe);
  load.set_probe(load_probe);
}

void in_main_loop(const firmware::FastStatus& status) {
  if (kCheck != kPeriods || speed_fires.count <= kSpeedTicksToCheck) {
    return;
  }
  report("5 ms loop", speed_fires);
  report("40 ms loop", load_fires);
  // The interrupt latency varies by the instruction it lands on: 1 % of the period.
  const bool ok = within(speed_fires, 5'000, 50) && within(load_fires, 40'000, 400) &&
                  load_fires.count + 1U >= speed_fires.count / 8U && status.overruns == 0U;
  cortex_m::semihosting::write(ok ? "periods: pass\n" : "periods: FAIL\n");
  cortex_m::semihosting::exit(ok ? 0 : 1);
}

void on_watchdog_interrupt(FreeRunningClock& clock, const PinImage& pins) {
  if (hang.marker == kHangMarker) {
    const auto since = static_cast<std::uint32_t>(clock.ticks()) - hang.hang_at_ticks_lo;
    hang.nmi_after_us = static_cast<std::uint32_t>(since / kTicksPerUs);
    hang.outputs_after_nmi = pins.output_levels;
    hang.dac_after_nmi = pins.analog_out;
    ++hang.nmi_seen;
  }
}

}  // namespace board::mps2::checks

#endif

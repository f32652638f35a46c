// The composition root of the production controller: clocks, then the drivers, then the
// firmware on them. TIM2 runs the 5 ms loop and pends the 40 ms loop (TIM7's vector) on
// every 8th tick; the IWDG guards both; USART2 is the operator link; flash sectors 1 and
// 2 hold the parameters. Everything is static: no heap.
#include <cstdint>
#include <new>

#include "board/cortex_m/core.hpp"
#include "board/cortex_m/startup.hpp"
#include "board/stm32f407/analog.hpp"
#include "board/stm32f407/board.hpp"
#include "board/stm32f407/clock_tree.hpp"
#include "board/stm32f407/flash_store.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/timers.hpp"
#include "board/stm32f407/usart.hpp"
#include "board/stm32f407/watchdog.hpp"
#include "firmware/firmware.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace): the composition root

// The production log outlives a restart of the loops (docs/firmware.md): it lives in
// .noinit, which start-up neither loads nor clears, inside a union whose constructor
// leaves it alone, so nothing runs over last run's records. It is built afresh when the
// RAM cannot hold them (power on, brown-out) or does not look like a log.
struct RetainedLog {
  static constexpr std::uint32_t kMagic = 0x4C4F4753U;  // "LOGS"
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init): deliberately left as found
  constexpr RetainedLog() {}
  std::uint32_t magic;
  std::uint32_t magic_inverse;
  union {
    firmware::ProductionLog log;
  };
};

// NOLINTBEGIN(cppcoreguidelines-avoid-non-const-global-variables): the board's parts
// live for the program and the vector table reaches them.
[[gnu::section(".noinit")]] RetainedLog retained_log;
PendedTimer load_timer;
LoopTimer speed_timer(load_timer);
MicrosecondClock clock;
LinkRxRing link_rx;
LinkTxRing link_tx;
Usart link(link_rx, link_tx);
// NOLINTEND(cppcoreguidelines-avoid-non-const-global-variables)

// RCC_CSR says why the chip reset; power-on and brown-out leave the SRAM undefined.
bool ram_was_lost() {
  const std::uint32_t csr = board::cortex_m::read32(reg::rcc::kCsr);
  board::cortex_m::set_bits32(reg::rcc::kCsr, reg::rcc::kCsrRmvf);  // the next reset's own
  return (csr & (reg::rcc::kCsrPorrstf | reg::rcc::kCsrBorrstf)) != 0U;
}

firmware::ProductionLog& production_log(bool ram_lost) {
  RetainedLog& r = retained_log;
  const bool marked = r.magic == RetainedLog::kMagic && r.magic_inverse == ~RetainedLog::kMagic;
  if (ram_lost || !marked || r.log.size() > firmware::ProductionLog::kCapacity ||
      r.log.total() < r.log.size()) {
    ::new (static_cast<void*>(&r.log)) firmware::ProductionLog();
    r.magic = RetainedLog::kMagic;
    r.magic_inverse = ~RetainedLog::kMagic;
  }
  return r.log;
}

// Nothing runs the loops: drive off, backup selected, alarm lit, and wait. If the
// watchdog was started it resets the board, which retries; if not, this is the end.
[[noreturn]] void park(GpioOutput& forward, GpioOutput& reverse, GpioOutput& select,
                       GpioOutput& alarm) {
  board::cortex_m::disable_interrupts();
  forward.set_inactive();
  reverse.set_inactive();
  select.set_inactive();
  alarm.set_active();
  for (;;) {
    asm volatile("wfi");  // NOLINT(hicpp-no-assembler): sleep until the watchdog resets
  }
}

}  // namespace

extern "C" void stm32_tim2() {
  speed_timer.on_interrupt();
}
extern "C" void stm32_tim7() {
  load_timer.on_interrupt();
}
extern "C" void stm32_tim5() {
  clock.on_interrupt();
}
extern "C" void stm32_usart2() {
  link.on_interrupt();
}
extern "C" void saw_after_main(int /*result*/) {
  board::cortex_m::system_reset();
}

extern "C" int saw_main() {
  const bool ram_lost = ram_was_lost();
  const ClockTreeResult clocks = start_clock_tree();

  // The outputs first, in their safe states; the alarm lit until the firmware says
  // otherwise.
  static GpioOutput drive_forward(kDriveForwardPin);
  static GpioOutput drive_reverse(kDriveReversePin);
  static GpioOutput computer_select(kComputerSelectPin);
  static GpioOutput alarm(kAlarmPin);
  drive_forward.configure(hal::State::inactive);
  drive_reverse.configure(hal::State::inactive);
  computer_select.configure(hal::State::inactive);
  alarm.configure(hal::State::active);
  if (clocks.status != hal::Status::ok) {
    park(drive_forward, drive_reverse, computer_select, alarm);  // no rate in board.hpp holds
  }

  static GpioInput inputs[8] = {GpioInput(kEmergencyStopPin), GpioInput(kDriveReadyPin),
                                GpioInput(kAtLoadingPin),     GpioInput(kAtEntryPin),
                                GpioInput(kLogFacePin),       GpioInput(kTailPin),
                                GpioInput(kForwardLimitPin),  GpioInput(kReverseLimitPin)};
  for (GpioInput& input : inputs) {
    input.configure();
  }
  // Timers and the ADC stop with the core under a debugger, so a breakpoint does not
  // pile up ticks (the watchdog does the same in its start()).
  board::cortex_m::set_bits32(reg::dbgmcu::kApb1Fz,
                              reg::dbgmcu::kTim2Stop | reg::dbgmcu::kTim5Stop);
  clock.start();
  static AdcSampler sampler(clock);
  static AdcInput saw_current(sampler, 0);
  static AdcInput tachometer(sampler, 1);
  static AdcInput armature_current(sampler, 2);
  static DacOutput drive_reference;
  sampler.start();
  drive_reference.start();
  static_cast<void>(link.start());  // refuses only a baud rate board.hpp already asserts
  static IndependentWatchdog watchdog;
  static FlashParameterStore store(clock, watchdog);

  static const firmware::Io io{saw_current,   tachometer,    armature_current, drive_reference,
                               drive_forward, drive_reverse, computer_select,  alarm,
                               inputs[0],     inputs[1],     inputs[2],        inputs[3],
                               inputs[4],     inputs[5],     inputs[6],        inputs[7],
                               clock,         speed_timer,   load_timer,       link,
                               watchdog,      store};
  static const firmware::Scaling scaling{kSawCurrentInput.scaling, kTachometerInput.scaling,
                                         kArmatureCurrentInput.scaling,
                                         kDriveReferenceOutput.scaling};
  static firmware::Firmware fw(io, scaling, production_log(ram_lost));

  if (fw.start() != hal::Status::ok) {
    park(drive_forward, drive_reverse, computer_select, alarm);
  }
  for (;;) {
    fw.background();
  }
}

// The timer-driven image: the firmware on the emulated board as on a real one. TIMER0
// runs the 5 ms loop, TIMER1 the 40 ms loop at a lower priority, the CMSDK watchdog
// guards both, and the operator link is UART0. The board has no plant I/O, so the pins
// keep their reset levels (the emergency-stop contact reads open).
//
// Built three more times as target tests (SAW_MPS2_CHECK, see CMakeLists.txt): the loop
// periods against the free-running timer, and a hang in either loop caught by the
// watchdog. The check code only probes; the firmware and its wiring are the same.
#include "board/cortex_m/core.hpp"
#include "board/cortex_m/startup.hpp"
#include "board/mps2/board.hpp"
#include "board/mps2/cmsdk.hpp"
#include "board/mps2/pins.hpp"
#include "board/mps2/ram_flash.hpp"
#include "board/mps2/reset_cause.hpp"
#include "board/mps2/vectors.hpp"
#include "board/mps2/wiring.hpp"
#include "firmware/firmware.hpp"
#include "mps2_checks.hpp"

namespace {

using namespace board::mps2;  // NOLINT(google-build-using-namespace): the composition root

// NOLINTBEGIN(cppcoreguidelines-avoid-non-const-global-variables): the board's parts
// live for the program and the vector table reaches them.
PinImage pins;
[[gnu::section(".noinit")]] RamFlashCells flash_cells;
CmsdkUart operator_uart(kUart0Base);
CmsdkTimer speed_timer(kTimer0Base, kTimer0Irq, kSpeedLoopPriority);
CmsdkTimer load_timer(kTimer1Base, kTimer1Irq, kLoadLoopPriority);
FreeRunningClock clock;
// NOLINTEND(cppcoreguidelines-avoid-non-const-global-variables)

}  // namespace

extern "C" void mps2_timer0() {
  speed_timer.fire();
}
extern "C" void mps2_timer1() {
  load_timer.fire();
}
extern "C" void mps2_uart0_rx() {
  operator_uart.service_receive();
}
extern "C" void mps2_nmi() {
  // The watchdog's first expiry: the loops are stuck. Drop the outputs, note why, and
  // reset now (the hardware's second expiry is the backstop).
  pins.output_levels = 0;
  pins.analog_out = kDriveReferenceZeroCounts;
  record_reset_cause(pil::ResetCause::watchdog);
  board::mps2::checks::on_watchdog_interrupt(clock, pins);
  board::cortex_m::system_reset();
}
extern "C" void saw_after_main(int result) {
  board::mps2::checks::after_main(result);
}

extern "C" int saw_main() {
  std::uint32_t exception = 0;
  const pil::ResetCause cause = take_reset_cause(exception);
  board::cortex_m::systick_start_free_running();
  clock.start();
  operator_uart.start(kOperatorLinkBaud, kUart0RxIrq, true);
  // "BOOT saw-mps2 reset=<cause> exception=<number>": before the firmware owns the link.
  char number[12] = {};
  std::size_t digits = 0;
  for (std::uint32_t e = exception; digits == 0 || e != 0U; e /= 10U) {
    number[digits++] = static_cast<char>('0' + e % 10U);
  }
  char line[64] = "BOOT saw-mps2 reset=";
  std::size_t at = 20;
  for (const char* c = name(cause); *c != '\0'; ++c) {
    line[at++] = *c;
  }
  for (const char* c = " exception="; *c != '\0'; ++c) {
    line[at++] = *c;
  }
  while (digits > 0) {
    line[at++] = number[--digits];
  }
  line[at] = '\n';
  operator_uart.write_blocking(line);

  static PinWiring wiring(pins);
  static CmsdkWatchdog watchdog;
  static RamFlashStore store(flash_cells);
  static firmware::ProductionLog production_log;
  static const firmware::Io io = wiring.io({.clock = clock,
                                            .speed_timer = speed_timer,
                                            .load_timer = load_timer,
                                            .link = operator_uart,
                                            .watchdog = watchdog,
                                            .store = store});
  static firmware::Firmware fw(io, kScaling, production_log);

  board::mps2::checks::at_boot(cause, pins);
  board::mps2::checks::install(speed_timer, load_timer, clock, pins);
  if (fw.start() != hal::Status::ok) {
    return 1;
  }
  for (;;) {
    // Spin, not WFI: under QEMU's -icount with sleep=off, WFI loses periodic interrupts.
    fw.background();
    board::mps2::checks::in_main_loop(fw.status());
  }
}

// The composition root of the production controller: clocks, then the drivers, then the
// firmware on them. TIM2 runs the 5 ms loop and pends the 40 ms loop (TIM7's vector) on
// every 8th tick; the IWDG guards both; USART2 is the operator link; flash sectors 1 and
// 2 hold the parameters; ADC2, on TIM3's 2 kHz, samples the saw's phase current and
// voltage into a DMA ring for the 5 ms loop's true-power measure. Before the firmware
// starts, one boot line on the link says why the chip reset, how the clock tree came up
// and which exception (if any) reset it (boot_report.hpp). Everything is static: no heap.
#include <cstdint>
#include <new>

#include "board/cortex_m/core.hpp"
#include "board/cortex_m/startup.hpp"
#include "board/stm32f407/analog.hpp"
#include "board/stm32f407/board.hpp"
#include "board/stm32f407/boot_report.hpp"
#include "board/stm32f407/clock_tree.hpp"
#include "board/stm32f407/flash_store.hpp"
#include "board/stm32f407/gpio.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/timers.hpp"
#include "board/stm32f407/usart.hpp"
#include "board/stm32f407/watchdog.hpp"
#include "board/stm32f407/waveform.hpp"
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
  // The link's receive errors so far, for the next boot line; with its own check word,
  // so a layout from another image reads as 0.
  std::uint32_t receive_errors;
  std::uint32_t receive_errors_inverse;
};

constexpr firmware::Scaling kFirmwareScaling{.saw_current = kSawCurrentInput.scaling,
                                             .tachometer = kTachometerInput.scaling,
                                             .armature_current = kArmatureCurrentInput.scaling,
                                             .drive_reference = kDriveReferenceOutput.scaling,
                                             .phase_current = kPhaseCurrentInput.scaling,
                                             .phase_voltage = kPhaseVoltageInput.scaling,
                                             .waveform_rate_hz = kWaveformRateHz};

// NOLINTBEGIN(cppcoreguidelines-avoid-non-const-global-variables): the board's parts
// live for the program and the vector table reaches them.
[[gnu::section(".noinit")]] RetainedLog retained_log;
PendedTimer load_timer;
LoopTimer speed_timer(load_timer);
MicrosecondClock clock;
WaveformSampler waveform(clock);
LinkRxRing link_rx;
LinkTxRing link_tx;
Usart link(link_rx, link_tx);
// NOLINTEND(cppcoreguidelines-avoid-non-const-global-variables)

// RCC_CSR's reset flags, read before RMVF clears them so that the next reset's flags
// are its own.
std::uint32_t take_reset_flags() {
  const std::uint32_t csr = board::cortex_m::read32(reg::rcc::kCsr);
  board::cortex_m::set_bits32(reg::rcc::kCsr, reg::rcc::kCsrRmvf);
  return csr;
}

// The previous run's receive errors (0 if the RAM was lost or holds no count), and this
// run's count from 0.
std::uint32_t take_receive_errors(bool ram_lost) {
  RetainedLog& r = retained_log;
  const bool kept = !ram_lost && r.receive_errors == ~r.receive_errors_inverse;
  const std::uint32_t previous = kept ? r.receive_errors : 0U;
  r.receive_errors = 0U;
  r.receive_errors_inverse = ~0U;
  return previous;
}

void keep_receive_errors(std::uint32_t count) {
  retained_log.receive_errors_inverse = ~count;
  retained_log.receive_errors = count;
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

// The output pins: configured first, in their safe states, with the alarm lit until the
// firmware says otherwise.
struct Outputs {
  GpioOutput drive_forward{kDriveForwardPin};
  GpioOutput drive_reverse{kDriveReversePin};
  GpioOutput computer_select{kComputerSelectPin};
  GpioOutput alarm{kAlarmPin};

  void configure_safe() {
    drive_forward.configure(hal::State::inactive);
    drive_reverse.configure(hal::State::inactive);
    computer_select.configure(hal::State::inactive);
    alarm.configure(hal::State::active);
  }
};

// Nothing runs the loops: drive off, backup selected, alarm lit, and wait. If the
// watchdog was started it resets the board, which retries; if not, this is the end.
[[noreturn]] void park(Outputs& o) {
  board::cortex_m::disable_interrupts();
  o.drive_forward.set_inactive();
  o.drive_reverse.set_inactive();
  o.computer_select.set_inactive();
  o.alarm.set_active();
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

namespace {

// "BOOT saw-stm32f407 ...", also after a clock-tree failure (on the HSI's rate), unless no
// clock is known at all. Blocking, with a bounded wait per byte.
void send_boot_line(std::uint32_t reset_flags, const ClockTreeResult& clocks,
                    std::uint32_t exception, std::uint32_t receive_errors) {
  const bool clocks_ok = clocks.status == hal::Status::ok;
  if (clocks.fault != ClockFault::hsi_not_restored &&
      link.start(clocks_ok ? kLinkBaud : kLinkBaudOnHsi) == hal::Status::ok) {
    const BootLine line =
        boot_line({reset_cause(reset_flags), clocks.fault, exception, receive_errors});
    static_cast<void>(link.write_blocking(line.text, line.length));
  }
}

// The contacts, and the timers and the ADC stopped with the core under a debugger, so a
// breakpoint does not pile up ticks (the watchdog does the same in its start()).
void start_inputs(GpioInput (&inputs)[8]) {
  for (GpioInput& input : inputs) {
    input.configure();
  }
  board::cortex_m::set_bits32(reg::dbgmcu::kApb1Fz,
                              reg::dbgmcu::kTim2Stop | reg::dbgmcu::kTim5Stop);
}

// The converters, once the clock runs: the samplers tell stale data by it.
void start_converters(AdcSampler& sampler, DacOutput& drive_reference) {
  sampler.start();
  drive_reference.start();
  waveform.start();
}

}  // namespace

extern "C" int saw_main() {
  // The vector table is sector 0's (stm32f407.ld): named, not left to the boot alias at 0.
  board::cortex_m::write32(board::cortex_m::kScbVtor, kFlashBase);
  asm volatile("dsb\n isb" ::: "memory");
  const std::uint32_t reset_flags = take_reset_flags();
  const bool lost_ram = ram_lost(reset_flags);
  const std::uint32_t exception = board::cortex_m::last_unexpected_exception();
  const std::uint32_t receive_errors = take_receive_errors(lost_ram);
  const ClockTreeResult clocks = start_clock_tree();

  static Outputs outputs;
  outputs.configure_safe();
  send_boot_line(reset_flags, clocks, exception, receive_errors);
  if (clocks.status != hal::Status::ok) {
    park(outputs);  // no rate in board.hpp holds
  }
  static GpioInput inputs[8] = {GpioInput(kEmergencyStopPin), GpioInput(kDriveReadyPin),
                                GpioInput(kAtLoadingPin),     GpioInput(kAtEntryPin),
                                GpioInput(kLogFacePin),       GpioInput(kTailPin),
                                GpioInput(kForwardLimitPin),  GpioInput(kReverseLimitPin)};
  start_inputs(inputs);
  clock.start();
  static AdcSampler sampler(clock);
  static AdcInput adc[3] = {AdcInput(sampler, 0), AdcInput(sampler, 1), AdcInput(sampler, 2)};
  static DacOutput drive_reference;
  start_converters(sampler, drive_reference);
  static IndependentWatchdog watchdog;
  static FlashParameterStore store(clock, watchdog);

  static const firmware::Io io{.saw_current = adc[0],
                               .tachometer = adc[1],
                               .armature_current = adc[2],
                               .drive_reference = drive_reference,
                               .drive_forward = outputs.drive_forward,
                               .drive_reverse = outputs.drive_reverse,
                               .computer_select = outputs.computer_select,
                               .alarm = outputs.alarm,
                               .emergency_stop = inputs[0],
                               .drive_ready = inputs[1],
                               .at_loading = inputs[2],
                               .at_entry = inputs[3],
                               .log_face = inputs[4],
                               .tail = inputs[5],
                               .forward_limit = inputs[6],
                               .reverse_limit = inputs[7],
                               .clock = clock,
                               .speed_timer = speed_timer,
                               .load_timer = load_timer,
                               .link = link,
                               .watchdog = watchdog,
                               .store = store,
                               .waveform = &waveform};
  static firmware::Firmware fw(io, kFirmwareScaling, production_log(lost_ram));
  if (fw.start() != hal::Status::ok) {
    park(outputs);
  }
  for (;;) {
    fw.background();
    keep_receive_errors(link.receive_errors());
  }
}

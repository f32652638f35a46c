#include "board/stm32f407/boot_report.hpp"

#include "board/stm32f407/registers.hpp"

namespace board::stm32f407 {
namespace {

namespace rcc = reg::rcc;

struct FlagCause {
  std::uint32_t flag;
  ResetCause cause;
};
constexpr FlagCause kByPriority[] = {
    {rcc::kCsrIwdgrstf, ResetCause::watchdog},  {rcc::kCsrWwdgrstf, ResetCause::window_watchdog},
    {rcc::kCsrLpwrrstf, ResetCause::low_power}, {rcc::kCsrSftrstf, ResetCause::software},
    {rcc::kCsrPorrstf, ResetCause::power_on},   {rcc::kCsrBorrstf, ResetCause::brown_out},
    {rcc::kCsrPinrstf, ResetCause::pin},
};

// Appends to a line, dropping what does not fit (the capacity covers the longest line).
class LineWriter {
 public:
  explicit LineWriter(BootLine& line) : line_(line) { line_.length = 0U; }
  LineWriter& text(const char* s) {
    for (; *s != '\0'; ++s) {
      put(*s);
    }
    return *this;
  }
  LineWriter& decimal(std::uint32_t value) {
    char digits[10] = {};
    std::size_t n = 0U;
    do {
      digits[n++] = static_cast<char>('0' + value % 10U);
      value /= 10U;
    } while (value != 0U);
    while (n > 0U) {
      put(digits[--n]);
    }
    return *this;
  }

 private:
  void put(char c) {
    if (line_.length < kBootLineCapacity) {
      line_.text[line_.length++] = c;
    }
  }
  BootLine& line_;
};

}  // namespace

ResetCause reset_cause(std::uint32_t csr) {
  for (const FlagCause& f : kByPriority) {
    if ((csr & f.flag) != 0U) {
      return f.cause;
    }
  }
  return ResetCause::unknown;
}

const char* reset_cause_name(ResetCause cause) {
  switch (cause) {
    case ResetCause::watchdog:
      return "watchdog";
    case ResetCause::window_watchdog:
      return "window_watchdog";
    case ResetCause::low_power:
      return "low_power";
    case ResetCause::software:
      return "software";
    case ResetCause::power_on:
      return "power_on";
    case ResetCause::brown_out:
      return "brown_out";
    case ResetCause::pin:
      return "pin";
    case ResetCause::unknown:
      break;
  }
  return "unknown";
}

const char* clock_fault_name(ClockFault fault) {
  switch (fault) {
    case ClockFault::none:
      return "ok";
    case ClockFault::hse_not_ready:
      return "hse_not_ready";
    case ClockFault::flash_latency:
      return "flash_latency";
    case ClockFault::pll_config:
      return "pll_config";
    case ClockFault::pll_not_locked:
      return "pll_not_locked";
    case ClockFault::switch_failed:
      return "switch_failed";
    case ClockFault::hsi_not_restored:
      return "hsi_not_restored";
  }
  return "unknown";
}

bool ram_lost(std::uint32_t csr) {
  return (csr & (rcc::kCsrPorrstf | rcc::kCsrBorrstf)) != 0U;
}

BootLine boot_line(const BootReport& report) {
  BootLine line{};
  LineWriter(line)
      .text("BOOT saw-stm32f407 reset=")
      .text(reset_cause_name(report.reset))
      .text(" clock=")
      .text(clock_fault_name(report.clock))
      .text(" exception=")
      .decimal(report.exception)
      .text(" rx_errors=")
      .decimal(report.receive_errors)
      .text("\n");
  return line;
}

}  // namespace board::stm32f407

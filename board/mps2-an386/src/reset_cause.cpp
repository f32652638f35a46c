#include "board/mps2/reset_cause.hpp"

#include "board/cortex_m/startup.hpp"

namespace board::mps2 {
namespace {
constexpr std::uint32_t kRecordMarker = 0x5EC0A5E5U;
struct Record {
  std::uint32_t marker;
  std::uint32_t cause;
};
[[gnu::section(".noinit")]] Record record;  // NOLINT: must survive the reset, so global
}  // namespace

pil::ResetCause take_reset_cause(std::uint32_t& exception) {
  exception = cortex_m::last_unexpected_exception();
  const bool valid = record.marker == kRecordMarker &&
                     record.cause <= static_cast<std::uint32_t>(pil::ResetCause::fault);
  record.marker = 0U;
  if (exception != 0U) {
    return pil::ResetCause::fault;
  }
  return valid ? static_cast<pil::ResetCause>(record.cause) : pil::ResetCause::power_on;
}

void record_reset_cause(pil::ResetCause cause) {
  record.cause = static_cast<std::uint32_t>(cause);
  record.marker = kRecordMarker;
}

const char* name(pil::ResetCause cause) {
  switch (cause) {
    case pil::ResetCause::power_on:
      return "power-on";
    case pil::ResetCause::watchdog:
      return "watchdog";
    case pil::ResetCause::fault:
      return "fault";
  }
  return "?";
}

}  // namespace board::mps2

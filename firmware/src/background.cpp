// The main loop's pass: the loops' news, the link's input, the listings and records out.
#include "firmware/background.hpp"

namespace firmware {
namespace {

constexpr std::size_t kMaxBytesPerPass = 256;  // bounded work per background pass

}  // namespace

Background::Background(const BackgroundIo& io, ProductionLog& log, const Ends& ends)
    : io_(io),
      log_(log),
      ends_(ends),
      parameters_(io.store, ends.parameters),
      relay_(ends.commands, ends.replies) {}

void Background::drain_records() {
  TelemetryRecord t{};
  while (ends_.telemetry.pop(t)) {
    latest_record_ = t;
    if (telemetry_on_) {
      send_telemetry(t, tx_);
    }
  }
  // In the cut both lags are as fresh as they get (T_N from the approach, T_j from the
  // entry), so one table a log at most is built for them, not one per fit.
  if (latest_record_.state == CycleState::cut) {
    parameters_.adopt_lags(latest_record_.load_lag_s, latest_record_.speed_lag_s);
  }
  BoardRecord b{};
  while (ends_.boards.pop(b)) {
    log_.append(b);
  }
}

// One line at a time: while a command waits for the 5 ms loop, or a listing goes out,
// input stays queued in the port, so replies keep the order of the commands.
void Background::read_link(std::int64_t now_us) {
  std::uint8_t byte = 0;
  for (std::size_t n = 0; n < kMaxBytesPerPass && !relay_.waiting() && !listing_.busy() &&
                          io_.link.read(&byte, 1) == 1;
       ++n) {
    const LineAssembler::Event e = assembler_.feed(byte);
    if (e == LineAssembler::Event::none) {
      continue;
    }
    ends_.link_activity_ms.store(static_cast<std::uint32_t>(now_us / 1000));
    if (e == LineAssembler::Event::too_long) {
      tx_.error(ErrorCode::line_too_long, "line too long");
    } else if (e == LineAssembler::Event::binary) {
      tx_.error(ErrorCode::binary, "binary data");
    } else {
      handle_line(assembler_.line(), assembler_.length());
    }
  }
}

void Background::run() {
  std::uint32_t sequence = 0;
  TickWindow window_read{};
  if (ends_.window.read(window_read, sequence)) {
    window_ = window_read;
  }
  FastStatus status_read{};
  if (ends_.status.read(status_read, sequence)) {
    status_ = status_read;
  }
  relay_.answer(tx_);
  const std::int64_t now_us = io_.clock.now().since_boot().count_us();
  relay_.check_timeout(now_us, tx_);
  read_link(now_us);
  listing_.continue_listing(parameters_.config(), log_, tx_);
  drain_records();
  tx_.flush(io_.link);
}

}  // namespace firmware

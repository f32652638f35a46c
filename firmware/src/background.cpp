// The background (main loop): the operator link, replies and telemetry, parameter
// changes and saves, and tuner rebuilds. Never in an interrupt; bounded per call.
#include "firmware/firmware.hpp"
#include "firmware/operator_commands.hpp"
#include "firmware/parameter_table.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

constexpr std::size_t kMaxBytesPerCall = 256;  // bounded work per background pass
constexpr std::int64_t kReplyTimeoutUs = 100000;

}  // namespace

void Firmware::send(const char* text, std::size_t length) {
  if (tx_size_ + length + 1 > sizeof(tx_)) {
    ++bg_telemetry_dropped_;  // never block: a line that does not fit is dropped, counted
    return;
  }
  for (std::size_t i = 0; i < length; ++i) {
    tx_[tx_size_++] = static_cast<std::uint8_t>(text[i]);
  }
  tx_[tx_size_++] = '\n';
}

void Firmware::reply_ok(const char* text) {
  char line[kMaxLineBytes + 4];
  TextWriter w(line, sizeof(line));
  w.text("OK");
  if (text[0] != '\0') {
    w.character(' ').text(text);
  }
  send(w.data(), w.size());
}

void Firmware::reply_error(ErrorCode error, const char* message) {
  char line[128];
  TextWriter w(line, sizeof(line));
  w.text("ERR ").integer(code(error)).character(' ').text(message);
  send(w.data(), w.size());
}

void Firmware::flush_tx() {
  if (tx_size_ == 0) {
    return;
  }
  const std::size_t written = io_.link.write(tx_, tx_size_);
  for (std::size_t i = written; i < tx_size_; ++i) {
    tx_[i - written] = tx_[i];
  }
  tx_size_ -= written;
}

void Firmware::publish_config() {
  config_box_.publish({bg_config_, fast_limits(bg_config_)});
}

control::SelfTunerConfig<float> tuner_config(const Config& c) {
  control::SelfTunerConfig<float> t;
  t.sample_period_s = kLoadPeriod.as_seconds();
  t.speed_loop_time_constant_s = c.speed_loop_time_constant_s;
  t.load_time_constant_s = c.load_time_constant_s;
  t.speed_loop_gain = c.speed_loop_gain;
  t.control_weight = c.control_weight;
  t.current_base_a = c.current_base_a;
  t.speed_base_rpm = c.speed_base_rpm;
  t.horizon_samples = static_cast<int>(c.horizon_samples);
  return t;
}

void Firmware::forward_command(CycleCommand c) {
  pending_id_ = next_command_id_++;
  if (!commands_.push({pending_id_, c})) {
    reply_error(ErrorCode::busy, "busy");
    return;
  }
  awaiting_reply_ = true;
  awaiting_since_us_ = io_.clock.now().since_boot().count_us();
}

void Firmware::handle_reply(const CommandReply& reply) {
  if (!awaiting_reply_ || reply.id != pending_id_) {
    return;
  }
  awaiting_reply_ = false;
  if (reply.faults_remaining != 0U) {
    char text[160];
    TextWriter w(text, sizeof(text));
    w.text("faults remain:");
    for (int f = 0; f < kFaultCount; ++f) {
      if ((reply.faults_remaining & (1U << static_cast<unsigned>(f))) != 0U) {
        w.character(' ').text(kFaults[f].name);
      }
    }
    reply_error(ErrorCode::faults_latched, w.data());
    return;
  }
  switch (reply.result) {
    case CommandResult::accepted:
      reply_ok("");
      break;
    case CommandResult::wrong_state:
      reply_error(ErrorCode::wrong_state, "not allowed in this state");
      break;
    case CommandResult::faults_latched:
      reply_error(ErrorCode::faults_latched, "faults latched: RESET first");
      break;
    case CommandResult::log_not_loaded:
      reply_error(ErrorCode::log_not_loaded, "no log loaded: LOADED first");
      break;
  }
}

void Firmware::drain_records() {
  TelemetryRecord t{};
  while (telemetry_.pop(t)) {
    if (telemetry_on_) {
      send_telemetry(t);
    }
  }
  BoardRecord b{};
  while (board_records_.pop(b)) {
    production_log_.append(b);
  }
}

void Firmware::background() {
  std::uint32_t window_sequence = 0;
  TickWindow snapshot{};
  if (window_box_.read(snapshot, window_sequence)) {
    bg_window_ = snapshot;
  }
  FastStatus fast_status{};
  if (status_box_.read(fast_status, window_sequence)) {
    bg_status_ = fast_status;
  }
  CommandReply reply{};
  while (replies_.pop(reply)) {
    handle_reply(reply);
  }
  const std::int64_t now_us = io_.clock.now().since_boot().count_us();
  if (awaiting_reply_ && now_us - awaiting_since_us_ > kReplyTimeoutUs) {
    awaiting_reply_ = false;
    reply_error(ErrorCode::busy, "no answer from the control loop");
  }
  // One line at a time: while a command waits for the 5 ms loop, input stays queued in
  // the port, so replies keep the order of the commands.
  std::uint8_t byte = 0;
  // Nor while a listing goes out.
  for (std::size_t n = 0; n < kMaxBytesPerCall && !awaiting_reply_ && listing_ == Listing::none &&
                          io_.link.read(&byte, 1) == 1;
       ++n) {
    const LineAssembler::Event e = assembler_.feed(byte);
    if (e == LineAssembler::Event::none) {
      continue;
    }
    last_link_rx_ms_.store(static_cast<std::uint32_t>(now_us / 1000), std::memory_order_release);
    if (e == LineAssembler::Event::too_long) {
      reply_error(ErrorCode::line_too_long, "line too long");
    } else if (e == LineAssembler::Event::binary) {
      reply_error(ErrorCode::binary, "binary data");
    } else {
      handle_line(assembler_.line(), assembler_.length());
    }
  }
  continue_listing();
  drain_records();
  flush_tx();
}

}  // namespace firmware

#include "firmware/command_relay.hpp"

#include "firmware/faults.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

constexpr std::int64_t kReplyTimeoutUs = 100000;

}  // namespace

void CommandRelay::forward(CycleCommand command, const CycleArguments& arguments, hal::Clock& clock,
                           LinkTransmitter& tx) {
  pending_id_ = next_id_++;
  if (!requests_.push({pending_id_, command, arguments})) {
    tx.error(ErrorCode::busy, "busy");
    return;
  }
  waiting_ = true;
  waiting_since_us_ = clock.now().since_boot().count_us();
}

void CommandRelay::answer(LinkTransmitter& tx) {
  CommandReply r{};
  while (replies_.pop(r)) {
    reply(r, tx);
  }
}

void CommandRelay::check_timeout(std::int64_t now_us, LinkTransmitter& tx) {
  if (waiting_ && now_us - waiting_since_us_ > kReplyTimeoutUs) {
    waiting_ = false;
    tx.error(ErrorCode::busy, "no answer from the control loop");
  }
}

void CommandRelay::reply(const CommandReply& reply, LinkTransmitter& tx) {
  if (!waiting_ || reply.id != pending_id_) {
    return;  // the answer to a command already reported as unanswered
  }
  waiting_ = false;
  if (reply.faults_remaining != 0U) {
    char text[160];
    TextWriter w(text, sizeof(text));
    w.text("faults remain:");
    for (int f = 0; f < kFaultCount; ++f) {
      if ((reply.faults_remaining & (1U << static_cast<unsigned>(f))) != 0U) {
        w.character(' ').text(kFaults[f].name);
      }
    }
    tx.error(ErrorCode::faults_latched, w.data());
    return;
  }
  switch (reply.result) {
    case CommandResult::accepted:
      tx.ok("");
      break;
    case CommandResult::wrong_state:
      tx.error(ErrorCode::wrong_state, "not allowed in this state");
      break;
    case CommandResult::faults_latched:
      tx.error(ErrorCode::faults_latched, "faults latched: RESET first");
      break;
    case CommandResult::log_not_loaded:
      tx.error(ErrorCode::log_not_loaded, "no log loaded: LOADED first");
      break;
    case CommandResult::plane_outside_log:
      tx.error(ErrorCode::out_of_range, "plane outside the scanned log");
      break;
  }
}

}  // namespace firmware

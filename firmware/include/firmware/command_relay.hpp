// The cycle commands of the operator link, relayed to the 5 ms loop that owns the cycle
// and the faults, one at a time: the next line waits until the loop has answered, so
// replies keep the order of the commands. An answer that does not come within 100 ms
// is reported, never waited for.
#pragma once

#include <cstdint>

#include "firmware/cycle.hpp"
#include "firmware/link_transmitter.hpp"
#include "firmware/mailboxes.hpp"
#include "hal/services.hpp"

namespace firmware {

class CommandRelay {
 public:
  CommandRelay(Queue<CommandRequest, 8>::Producer requests,
               Queue<CommandReply, 8>::Consumer replies)
      : requests_(requests), replies_(replies) {}

  // Queued for the loop, and the time taken when it was (`clock`).
  void forward(CycleCommand command, const CycleArguments& arguments, hal::Clock& clock,
               LinkTransmitter& tx);
  // The 5 ms loop's answers since the last pass, replied.
  void answer(LinkTransmitter& tx);
  // A command the loop has not answered in time, reported and given up.
  void check_timeout(std::int64_t now_us, LinkTransmitter& tx);
  bool waiting() const { return waiting_; }

 private:
  void reply(const CommandReply& reply, LinkTransmitter& tx);

  Queue<CommandRequest, 8>::Producer requests_;
  Queue<CommandReply, 8>::Consumer replies_;
  bool waiting_ = false;
  std::uint32_t next_id_ = 1;
  std::uint32_t pending_id_ = 0;
  std::int64_t waiting_since_us_ = 0;
};

}  // namespace firmware

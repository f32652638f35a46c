// What the operator link reports, formatted (docs/protocol.md): the status, the faults,
// the parameter and production-log listings and the telemetry lines.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/link_transmitter.hpp"
#include "firmware/production_log.hpp"
#include "firmware/records.hpp"

namespace firmware {

// The 5 ms loop's status, and what the 40 ms loop identified as of its last record.
void send_status(const FastStatus& s, const TelemetryRecord& identified, const Config& c,
                 LinkTransmitter& tx);
void send_faults(std::uint32_t faults, LinkTransmitter& tx);
// T time_ms state position_m feed_m_min current_a setpoint_a kj p0 p1 p2 faults_hex
void send_telemetry(const TelemetryRecord& r, LinkTransmitter& tx);

// PARAMS and LOG answer with a head line, then one line per item. The items go out as
// the transmit buffer drains (continue_listing on every background pass), so a listing
// longer than the buffer loses nothing; input waits until it is done, so no other reply
// lands in the middle of it.
class Listing {
 public:
  void start_parameters(LinkTransmitter& tx);
  // By board number, oldest first: boards cut while the listing goes out are not in it.
  void start_log(const ProductionLog& log, LinkTransmitter& tx);
  void continue_listing(const Config& c, const ProductionLog& log, LinkTransmitter& tx);
  bool busy() const { return what_ != What::none; }

 private:
  enum class What : std::uint8_t { none, parameters, log };
  What what_ = What::none;
  std::size_t next_ = 0;  // parameter index, or board number
  std::size_t end_ = 0;
};

}  // namespace firmware

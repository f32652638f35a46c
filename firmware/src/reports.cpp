// What the operator link reports: status, faults, parameters, the production log and
// the telemetry lines (formats in docs/protocol.md).
#include "firmware/firmware.hpp"
#include "firmware/parameter_table.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

void fault_names(TextWriter& w, std::uint32_t faults) {
  if (faults == 0U) {
    w.text("none");
    return;
  }
  bool first = true;
  for (int f = 0; f < kFaultCount; ++f) {
    if ((faults & (1U << static_cast<unsigned>(f))) != 0U) {
      if (!first) {
        w.character(',');
      }
      w.text(kFaults[f].name);
      first = false;
    }
  }
}

}  // namespace

void Firmware::send_status() {
  const FastStatus& s = bg_status_;
  const Config& c = bg_config_;
  char text[200];
  TextWriter w(text, sizeof(text));
  w.text("state=").text(name(s.state));
  w.text(" computer=").integer(s.computer_in_control ? 1 : 0);
  w.text(" position_m=").fixed(s.position_m, 3);
  w.text(" feed_m_min=").fixed(m_min_from_rpm(s.speed_rpm, c.feed_per_rpm_m_s), 2);
  w.text(" saw_current_a=").fixed(s.saw_current_a, 2);
  w.text(" boards=").unsigned_integer(s.boards);
  w.text(" overruns=").unsigned_integer(s.overruns);
  w.text(" faults=");
  fault_names(w, s.faults);
  reply_ok(w.data());
}

void Firmware::send_faults() {
  char text[200];
  TextWriter w(text, sizeof(text));
  fault_names(w, bg_status_.faults);
  reply_ok(w.data());
}

// PARAMS and LOG answer with a head line, then one line per item. The items go out as
// the transmit buffer drains (continue_listing(), every background pass), so a listing
// longer than the buffer loses nothing; input waits until it is done, so no other reply
// lands in the middle of it.
void Firmware::send_params() {
  char text[40];
  TextWriter head(text, sizeof(text));
  head.text("count=").unsigned_integer(kParameterCount);
  reply_ok(head.data());
  listing_ = Listing::params;
  listing_next_ = 0;
  listing_end_ = kParameterCount;
}

void Firmware::send_log() {
  char text[40];
  TextWriter head(text, sizeof(text));
  head.text("count=").unsigned_integer(production_log_.size());
  reply_ok(head.data());
  // By board number, oldest first: boards cut while the listing goes out are not in it.
  listing_ = Listing::log;
  listing_end_ = production_log_.total() + 1U;
  listing_next_ = listing_end_ - production_log_.size();
}

void Firmware::continue_listing() {
  while (listing_ != Listing::none && listing_next_ < listing_end_ &&
         sizeof(tx_) - tx_size_ > kMaxLineBytes + 1) {
    if (listing_ == Listing::params) {
      send_parameter_line(kParameters[listing_next_]);
    } else {
      // Present unless 32 more boards were cut meanwhile; the ring then dropped it.
      const std::size_t oldest = production_log_.total() + 1U - production_log_.size();
      if (listing_next_ >= oldest) {
        send_board_line(production_log_[listing_next_ - oldest]);
      }
    }
    ++listing_next_;
  }
  if (listing_next_ >= listing_end_) {
    listing_ = Listing::none;
  }
}

void Firmware::send_parameter_line(const ParameterInfo& p) {
  char text[kMaxLineBytes];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(bg_config_));
  w.character(' ').text(p.unit).text(" [").number(p.minimum).text(", ").number(p.maximum);
  w.character(']');
  reply_ok(w.data());
}

void Firmware::send_board_line(const BoardRecord& r) {
  char text[kMaxLineBytes];
  TextWriter w(text, sizeof(text));
  w.text("board=").unsigned_integer(r.number);
  w.text(" length_m=").fixed(r.length_m, 3);
  w.text(" cut_time_s=").fixed(r.cut_time_s, 2);
  w.text(" mean_feed_m_min=").fixed(r.mean_feed_m_min, 2);
  w.text(" min_feed_m_min=").fixed(r.min_feed_m_min, 2);
  w.text(" peak_current_a=").fixed(r.peak_current_a, 2);
  w.text(" mean_current_a=").fixed(r.mean_current_a, 2);
  w.text(" mean_kj=").fixed(r.mean_kj_a_per_rpm, 5);
  w.text(" max_kj=").fixed(r.max_kj_a_per_rpm, 5);
  w.text(" faults=");
  fault_names(w, r.faults);
  reply_ok(w.data());
}

// T time_ms state position_m feed_m_min current_a setpoint_a kj p0 p1 p2 faults_hex
void Firmware::send_telemetry(const TelemetryRecord& r) {
  char text[200];
  TextWriter w(text, sizeof(text));
  w.text("T ").integer(r.time_us / 1000).character(' ').text(name(r.state));
  w.character(' ').fixed(r.position_m, 3);
  w.character(' ').fixed(r.feed_m_min, 2);
  w.character(' ').fixed(r.load_current_a, 2);
  w.character(' ').fixed(r.setpoint_a, 2);
  w.character(' ').fixed(r.kj_a_per_rpm, 5);
  w.character(' ').fixed(r.p0, 3);
  w.character(' ').fixed(r.p1, 3);
  w.character(' ').fixed(r.p2, 3);
  w.character(' ').hex(r.faults, 4);
  send(w.data(), w.size());
}

}  // namespace firmware

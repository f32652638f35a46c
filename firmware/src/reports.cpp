#include "firmware/reports.hpp"

#include "firmware/faults.hpp"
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

void send_parameter_line(const ParameterInfo& p, const Config& c, LinkTransmitter& tx) {
  char text[LinkTransmitter::kMaxLineBytes];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(c));
  w.character(' ').text(p.unit).text(" [").number(p.minimum).text(", ").number(p.maximum);
  w.character(']');
  tx.ok(w.data());
}

void send_board_line(const BoardRecord& r, LinkTransmitter& tx) {
  char text[LinkTransmitter::kMaxLineBytes];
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
  tx.ok(w.data());
}

void send_head(std::size_t count, LinkTransmitter& tx) {
  char text[40];
  TextWriter head(text, sizeof(text));
  head.text("count=").unsigned_integer(count);
  tx.ok(head.data());
}

}  // namespace

void send_status(const FastStatus& s, const TelemetryRecord& identified, const Config& c,
                 LinkTransmitter& tx) {
  char text[LinkTransmitter::kMaxLineBytes];
  TextWriter w(text, sizeof(text));
  w.text("state=").text(name(s.state));
  w.text(" computer=").integer(s.computer_in_control ? 1 : 0);
  w.text(" position_m=").fixed(s.position_m, 3);
  w.text(" feed_m_min=").fixed(m_min_from_rpm(s.speed_rpm, c.feed_per_rpm_m_s), 2);
  w.text(" saw_current_a=").fixed(s.saw_current_a, 2);
  w.text(" boards=").unsigned_integer(s.boards);
  w.text(" overruns=").unsigned_integer(s.overruns);
  // What the firmware found of the machine; the open-ended fault list stays last.
  w.text(" no_load_a=").fixed(identified.no_load_current_a, 2);
  w.text(" tj_s=").fixed(identified.load_lag_s, 3);
  w.text(" tn_s=").fixed(identified.speed_lag_s, 4);
  // The gullet limit ahead of the blade, or "none" without the pass's height.
  w.text(" gullet_m_min=");
  if (identified.gullet_feed_m_min > 0.0F) {
    w.fixed(identified.gullet_feed_m_min, 1);
  } else {
    w.text("none");
  }
  w.text(" faults=");
  fault_names(w, s.faults);
  tx.ok(w.data());
}

void send_faults(std::uint32_t faults, LinkTransmitter& tx) {
  char text[200];
  TextWriter w(text, sizeof(text));
  fault_names(w, faults);
  tx.ok(w.data());
}

void send_telemetry(const TelemetryRecord& r, LinkTransmitter& tx) {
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
  w.character(' ').fixed(r.no_load_current_a, 2);
  w.character(' ').unsigned_integer(r.measure);
  w.character(' ').fixed(r.load_lag_s, 3);
  w.character(' ').fixed(r.speed_lag_s, 4);
  tx.send(w.data(), w.size());
}

void Listing::start_parameters(LinkTransmitter& tx) {
  send_head(kParameterCount, tx);
  what_ = What::parameters;
  next_ = 0;
  end_ = kParameterCount;
}

void Listing::start_log(const ProductionLog& log, LinkTransmitter& tx) {
  send_head(log.size(), tx);
  what_ = What::log;
  end_ = log.total() + 1U;
  next_ = end_ - log.size();
}

void Listing::continue_listing(const Config& c, const ProductionLog& log, LinkTransmitter& tx) {
  while (what_ != What::none && next_ < end_ && tx.has_room_for_a_line()) {
    if (what_ == What::parameters) {
      send_parameter_line(kParameters[next_], c, tx);
    } else {
      // Present unless 32 more boards were cut meanwhile; the ring then dropped it.
      const std::size_t oldest = log.total() + 1U - log.size();
      if (next_ >= oldest) {
        send_board_line(log[next_ - oldest], tx);
      }
    }
    ++next_;
  }
  if (next_ >= end_) {
    what_ = What::none;
  }
}

}  // namespace firmware

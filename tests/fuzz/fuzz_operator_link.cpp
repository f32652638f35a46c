// Fuzz target: the operator link (docs/protocol.md), typed at the firmware the way an
// operator's terminal would: the input is the byte stream, fed at the link's 115200 baud
// into the booted firmware on the simulated board (rig::SimulatedSaw), with the loops
// running meanwhile, and byte 0xFF for a pause of 100 ms. Valid commands in the input
// take effect (a cycle may start and cut); the point is what no input may ever do:
//  - a line out that is not OK / ERR <code> / telemetry in the documented form, longer
//    than the longest line, with a NaN or inf in it, or a parameter out of its limits;
//  - other than exactly one reply per command line, in order (ERR 4 and ERR 7 where the
//    framing calls for them), while no line was dropped for want of buffer;
//  - a reply inside a PARAMS listing, or a listing line out of table order;
//  - forward and reverse both on, or a reversal without the minimum dead time;
//  - a cut that ends before the tail, with the configuration at its defaults;
//  - a stalled link, a missed watchdog service or a loop overrun;
//  - a staged configuration that fails validation, or no "OK pong" afterwards.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "board/sim/board.hpp"
#include "board/sim/event_log.hpp"
#include "firmware/config.hpp"
#include "firmware/faults.hpp"
#include "firmware/line_assembler.hpp"
#include "firmware/parameter_table.hpp"
#include "fuzz_check.hpp"
#include "plant_sim/sawmill.hpp"
#include "protocol_lines.hpp"
#include "rig/simulated_saw.hpp"

namespace {

using saw::fuzz::require;
namespace sim = board::sim;

// 115200 baud 8N1 is 11.5 bytes per ms: the fastest a terminal can send.
constexpr std::size_t kBytesPerMs = 12;
constexpr int kStallLimitMs = 1000;  // the link never holds input this long
// Not sent: the operator waits 100 ms (up to 30 s an input). Every other byte value,
// binary ones included, goes down the link.
constexpr std::uint8_t kPause = 0xFF;
constexpr int kPauseMs = 100;
constexpr int kMaxPausedMs = 30000;

const plant_sim::Scenario& paper_scenario() {
  static const plant_sim::Scenario scenario = [] {
    const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                    "/tools/scenarios/paper-fig6.json");
    require(load.scenario.has_value(), "the bench scenario loads");
    return *load.scenario;
  }();
  return scenario;
}

// The replies the bytes call for, from the protocol's framing rules alone: a line is
// LF-ended, CR is ignored, over 96 characters is ERR 4, a byte outside printable ASCII
// and tab is ERR 7, and a line of nothing but blanks gets no reply.
enum class Expect : std::uint8_t { too_long, binary, command };

class LineModel {
 public:
  void feed(std::uint8_t byte) {
    if (byte == '\n') {
      if (too_long_) {
        expected_.push_back(Expect::too_long);
      } else if (binary_) {
        expected_.push_back(Expect::binary);
      } else if (has_word_) {
        expected_.push_back(Expect::command);
      }
      length_ = 0;
      too_long_ = binary_ = has_word_ = false;
      return;
    }
    if (byte == '\r') {
      return;
    }
    binary_ = binary_ || !((byte >= 0x20U && byte < 0x7FU) || byte == '\t');
    has_word_ = has_word_ || (byte != ' ' && byte != '\t');
    too_long_ = too_long_ || ++length_ > firmware::LineAssembler::kMaxLine;
  }
  const std::vector<Expect>& expected() const { return expected_; }

 private:
  std::vector<Expect> expected_;
  std::size_t length_ = 0;
  bool too_long_ = false;
  bool binary_ = false;
  bool has_word_ = false;
};

// Every non-telemetry line, split into replies and the item lines of listings.
class ReplyChecker {
 public:
  void take(const std::vector<std::string>& lines) {
    for (const std::string& line : lines) {
      saw::fuzz::check_reply(line);
      if (listing_left_ > 0) {
        if (params_) {
          saw::fuzz::check_parameter_item(line, item_);
        } else {
          require(line.starts_with("OK board="), "a LOG line is a board record");
        }
        ++item_;
        --listing_left_;
        continue;
      }
      replies_.push_back(line);
      if (line.starts_with("OK count=")) {
        const double n = saw::fuzz::number_of(line.substr(9), "a listing's count");
        require(n >= 0.0 && n <= static_cast<double>(firmware::kParameterCount),
                "a listing is PARAMS or a LOG of at most the log's size");
        listing_left_ = static_cast<std::size_t>(n);
        params_ = listing_left_ == firmware::kParameterCount;
        item_ = 0;
      }
    }
  }
  std::size_t replies() const { return replies_.size(); }
  bool listing_done() const { return listing_left_ == 0; }

  void match(const std::vector<Expect>& expected) const {
    require(replies_.size() == expected.size(), "exactly one reply per command line");
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const std::string& r = replies_[i];
      if (expected[i] == Expect::too_long) {
        require(r == "ERR 4 line too long", "an overlong line gets ERR 4, in its place");
      } else if (expected[i] == Expect::binary) {
        require(r == "ERR 7 binary data", "a line with binary bytes gets ERR 7, in its place");
      } else {
        require(!r.starts_with("ERR 4 ") && !r.starts_with("ERR 7 "),
                "a well-framed line is answered by its command");
      }
    }
  }

 private:
  std::vector<std::string> replies_;
  std::size_t listing_left_ = 0;
  std::size_t item_ = 0;
  bool params_ = false;
};

// The drive direction outputs, followed pin change by pin change (the board's event log,
// so no instant between two 1 ms samples is missed).
class InterlockWatch {
 public:
  void scan(const sim::OutputEventLog& log) {
    const std::uint64_t total = log.dropped() + log.size();
    const std::uint64_t fresh = total - seen_;
    require(fresh <= log.size(), "the interlock check sees every output event");
    for (std::size_t i = log.size() - static_cast<std::size_t>(fresh); i < log.size(); ++i) {
      apply(log[i]);
    }
    seen_ = total;
  }

 private:
  void apply(const sim::OutputEvent& e) {
    std::size_t d = 0;
    if (e.output == sim::Output::drive_reverse) {
      d = 1;
    } else if (e.output != sim::Output::drive_forward) {
      return;
    }
    const hal::Polarity polarity = d == 0 ? sim::kDriveForwardPolarity : sim::kDriveReversePolarity;
    const bool on = hal::to_state(e.level, polarity) == hal::State::active;
    const std::size_t other = 1 - d;
    if (on && !on_[d]) {
      require(!on_[other], "forward and reverse are never on together");
      require(!released_[other] || (e.at - released_at_[other]).count_us() >= kMinDeadTimeUs,
              "a reversal waits at least the shortest direction dead time");
    }
    if (!on && on_[d]) {
      released_[d] = true;
      released_at_[d] = e.at;
    }
    on_[d] = on;
  }

  // The least direction_dead_time_s the parameter table allows (0.02 s).
  static constexpr std::int64_t kMinDeadTimeUs = 20000;
  std::uint64_t seen_ = 0;
  bool on_[2] = {false, false};  // forward, reverse
  bool released_[2] = {false, false};
  hal::Instant released_at_[2] = {};
};

// A cut ends at the tail. With the configuration at its defaults (the machine the plant
// models: no setpoint, no-load or feed setting that could make the load current look
// gone), the cut may hand over to the tail stop only once the tail sensor has seen the
// tail; ending it earlier brakes and reverses the carriage with the blade in the log.
class CutEndWatch {
 public:
  void step(rig::SimulatedSaw& saw) {
    using firmware::CycleState;
    const CycleState state = saw.state();
    if (previous_ == CycleState::cut && state == CycleState::tail_stop &&
        at_defaults(saw.firmware().staged_config())) {
      const plant_sim::Sawmill& plant = saw.plant();
      const double tail_seen_m = plant.log().length_m() - plant.config().geometry.tail_warning_m;
      require(plant.truth().cut_position_m >= tail_seen_m - kMarginM,
              "a cut ends only at the tail (default configuration)");
    }
    previous_ = state;
  }

 private:
  static bool at_defaults(const firmware::Config& c) {
    const firmware::Config defaults{};
    for (const firmware::ParameterInfo& p : firmware::kParameters) {
      if (p.field.word(c) != p.field.word(defaults)) {
        return false;
      }
    }
    return true;
  }
  static constexpr double kMarginM = 0.05;  // the sensor read once per 5 ms tick, and more
  firmware::CycleState previous_ = firmware::CycleState::backup;
};

// Everything the firmware has said on the link so far.
struct Listener {
  void collect(rig::SimulatedSaw& saw) {
    checker.take(saw.take_lines());
    for (const std::string& t : saw.take_telemetry()) {
      saw::fuzz::check_telemetry(t, last_telemetry_ms);
    }
  }

  ReplyChecker checker;
  std::int64_t last_telemetry_ms = -1;
};

// The bytes go out at the link's rate; a pause byte lets time pass instead, so an input
// can take a cycle through the cut. A final LF ends an unterminated last line, so the
// PING at the end stands on its own.
class Typist {
 public:
  Typist(rig::SimulatedSaw& saw, Listener& listener) : saw_(saw), listener_(listener) {}

  void type(const std::uint8_t* data, std::size_t size) {
    for (std::size_t i = 0; i <= size; ++i) {
      if (i < size && data[i] == kPause) {
        pause();
        continue;
      }
      const std::uint8_t byte = i < size ? data[i] : std::uint8_t{'\n'};
      model_.feed(byte);
      chunk_.push_back(byte);
      if (chunk_.size() == kBytesPerMs || i == size) {
        send();
      }
    }
  }
  const LineModel& model() const { return model_; }

 private:
  void send() {
    std::size_t sent = 0;
    while (sent < chunk_.size()) {
      const auto from = chunk_.begin() + static_cast<std::ptrdiff_t>(sent);
      const std::size_t taken = saw_.board().operator_link().inject({from, chunk_.end()});
      sent += taken;
      stalled_ms_ = taken == 0 ? stalled_ms_ + 1 : 0;
      require(stalled_ms_ < kStallLimitMs, "the firmware keeps reading the link");
      saw_.run_for_ms(1);
      listener_.collect(saw_);
    }
    chunk_.clear();
  }

  // What was typed before the pause goes out first, as a terminal would have sent it.
  void pause() {
    send();
    if (paused_ms_ < kMaxPausedMs) {
      saw_.run_for_ms(kPauseMs);
      paused_ms_ += kPauseMs;
      listener_.collect(saw_);
    }
  }

  rig::SimulatedSaw& saw_;
  Listener& listener_;
  LineModel model_;
  std::vector<std::uint8_t> chunk_;
  int stalled_ms_ = 0;
  int paused_ms_ = 0;
};

// Every command answered (a cycle command within the 5 ms loop's 100 ms timeout), then a
// while longer to see that nothing else comes.
void await_replies(rig::SimulatedSaw& saw, Listener& listener, std::size_t wanted) {
  const auto budget_ms = static_cast<std::size_t>(500) + 110 * wanted;
  for (std::size_t ms = 0;
       ms < budget_ms && (listener.checker.replies() < wanted || !listener.checker.listing_done());
       ms += 5) {
    saw.run_for_ms(5);
    listener.collect(saw);
  }
  saw.run_for_ms(50);
  listener.collect(saw);
}

void check_replies(const ReplyChecker& checker, const LineModel& model, std::uint32_t dropped) {
  if (dropped == 0) {
    checker.match(model.expected());
  } else {
    // A full transmit buffer drops whole lines (counted): none may go missing otherwise.
    require(checker.replies() + dropped >= model.expected().size(),
            "a reply missing is a reply dropped");
  }
}

void check_left_healthy(rig::SimulatedSaw& saw) {
  require(saw.command("PING") == "OK pong", "the link answers PING after any input");
  require(firmware::validate(saw.firmware().staged_config()).error == firmware::ConfigError::none,
          "the staged configuration always passes validation");
  require(saw.board().watchdog().missed_services() == 0, "the watchdog is always serviced");
  require((saw.latched_faults() & firmware::bit(firmware::Fault::loop_overrun)) == 0U,
          "no input makes a loop miss its deadline");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rig::SimulatedSaw saw(paper_scenario());
  require(saw.boot() == hal::Status::ok, "the firmware boots");
  InterlockWatch interlock;
  CutEndWatch cut_end;
  saw.on_step([&] {
    interlock.scan(saw.board().output_events());
    cut_end.step(saw);
  });
  Listener listener;
  listener.collect(saw);
  const std::uint32_t dropped_before = saw.firmware().telemetry_dropped();

  Typist typist(saw, listener);
  typist.type(data, size);
  await_replies(saw, listener, typist.model().expected().size());
  check_replies(listener.checker, typist.model(),
                saw.firmware().telemetry_dropped() - dropped_before);
  check_left_healthy(saw);
  return 0;
}

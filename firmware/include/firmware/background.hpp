// The background context: the main loop, at the lowest priority, never in an interrupt
// and bounded per pass. It owns the operator link (lines in, commands, replies,
// listings, telemetry lines out), the parameters (parameters.hpp) and the production
// log's intake.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/command_relay.hpp"
#include "firmware/io.hpp"
#include "firmware/line_assembler.hpp"
#include "firmware/link_transmitter.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/parameters.hpp"
#include "firmware/production_log.hpp"
#include "firmware/reports.hpp"

namespace firmware {

inline constexpr char kVersion[] = "saw-feed 0.5.0";

class Background {
 public:
  struct Ends {
    Parameters::Ends parameters;
    SeqLock<TickWindow>::Reader window;
    SeqLock<FastStatus>::Reader status;
    Queue<CommandRequest, 8>::Producer commands;
    Queue<CommandReply, 8>::Consumer replies;
    Queue<TelemetryRecord, 16>::Consumer telemetry;
    Queue<BoardRecord, 4>::Consumer boards;
    Signal<std::uint32_t>::Writer link_activity_ms;
    Signal<bool>::Writer remote_control;
  };

  Background(const BackgroundIo& io, ProductionLog& log, const Ends& ends);

  // The parameters loaded and published; returns the start-up faults.
  std::uint32_t start() { return parameters_.start(); }
  // One pass of the main loop.
  void run();

  // The background's copies, for the tests and the bench.
  const TickWindow& last_window() const { return window_; }
  const FastStatus& status() const { return status_; }
  StoreOutcome boot_store_outcome() const { return parameters_.boot_outcome(); }
  const Config& staged_config() const { return parameters_.config(); }
  std::uint32_t telemetry_dropped() const { return tx_.dropped_lines(); }

 private:
  struct Token {
    const char* text;
    std::size_t length;
  };
  // A command of the link that takes a fixed number of words, or ON or OFF.
  struct Verb {
    const char* word;
    std::size_t words;
    void (Background::*run)(const Token* t);
  };
  struct Switch {
    const char* word;
    void (Background::*run)(bool on);
  };

  void read_link(std::int64_t now_us);
  void handle_line(const char* line, std::size_t length);
  bool dispatch_cycle_command(const Token* t, std::size_t n);
  bool dispatch_switch(const Token* t, std::size_t n);
  bool dispatch_verb(const Token* t, std::size_t n);
  void drain_records();

  // The commands, as the tables kVerbs and kSwitches call them.
  void on_version(const Token* t);
  void on_ping(const Token* t);
  void on_status(const Token* t);
  void on_faults(const Token* t);
  void on_params(const Token* t);
  void on_log(const Token* t);
  void on_get(const Token* t);
  void on_set(const Token* t);
  void on_override(const Token* t);
  void on_save(const Token* t);
  void on_defaults(const Token* t);
  void on_monitor(bool on);
  void on_telemetry(bool on);
  void on_remote(bool on);

  static const Verb kVerbs[];
  static const Switch kSwitches[];

  BackgroundIo io_;
  ProductionLog& log_;
  Ends ends_;
  Parameters parameters_;
  CommandRelay relay_;
  LinkTransmitter tx_{};
  Listing listing_{};
  LineAssembler assembler_{};
  bool telemetry_on_ = false;
  TickWindow window_{};
  FastStatus status_{};
  TelemetryRecord latest_record_{};  // the last the 40 ms loop sent, for STATUS
};

}  // namespace firmware

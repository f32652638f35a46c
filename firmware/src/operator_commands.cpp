// The operator link's commands (docs/protocol.md): a line split into words and answered
// through the command tables.
#include "firmware/operator_commands.hpp"
#include "firmware/background.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

constexpr std::size_t kMaxWords = 6;  // LOADED and its scanned log with its widths

constexpr std::size_t length_of(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') {
    ++n;
  }
  return n;
}

char upper(char c) {
  return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
}

// A number a cycle command may carry, and its range.
struct Argument {
  float low;
  float high;
};

// LOADED's scanned log: length [m], then its largest diameters [cm] at the end the blade
// enters and at the end it leaves, and optionally its widths [cm] across the planes at
// those ends. START's and NEXT's setworks plane: its distance from the log's axis [cm],
// either side.
constexpr Argument kScannedLog[] = {
    {0.1F, 20.0F}, {5.0F, 200.0F}, {5.0F, 200.0F}, {5.0F, 200.0F}, {5.0F, 200.0F}};
constexpr Argument kPlane[] = {{-100.0F, 100.0F}};

struct CycleWord {
  const char* word;
  CycleCommand command;
  const Argument* arguments;  // none, or the first `least` of them or all
  std::size_t count;
  std::size_t least;
};

constexpr CycleWord kCycleWords[] = {
    {"LOADED", CycleCommand::log_loaded, kScannedLog, 5, 3},
    {"START", CycleCommand::start, kPlane, 1, 1},
    {"STOP", CycleCommand::stop, nullptr, 0, 0},
    {"HOLD", CycleCommand::hold, nullptr, 0, 0},
    {"RESUME", CycleCommand::resume, nullptr, 0, 0},
    {"NEXT", CycleCommand::next_board, kPlane, 1, 1},
    {"DONE", CycleCommand::last_board, nullptr, 0, 0},
    {"HOME", CycleCommand::home, nullptr, 0, 0},
    {"RESET", CycleCommand::reset, nullptr, 0, 0},
    {"BACKUP", CycleCommand::to_backup, nullptr, 0, 0},
    {"COMPUTER", CycleCommand::to_computer, nullptr, 0, 0},
};

}  // namespace

const Background::Verb Background::kVerbs[] = {
    {"VERSION", 1, &Background::on_version},   {"PING", 1, &Background::on_ping},
    {"STATUS", 1, &Background::on_status},     {"FAULTS", 1, &Background::on_faults},
    {"PARAMS", 1, &Background::on_params},     {"LOG", 1, &Background::on_log},
    {"GET", 2, &Background::on_get},           {"SET", 3, &Background::on_set},
    {"OVERRIDE", 2, &Background::on_override}, {"SAVE", 1, &Background::on_save},
    {"DEFAULTS", 1, &Background::on_defaults},
};

const Background::Switch Background::kSwitches[] = {
    {"MONITOR", &Background::on_monitor},
    {"TELEMETRY", &Background::on_telemetry},
    {"REMOTE", &Background::on_remote},
};

namespace {

// Whether `t` is `word`, in any case.
template <typename Token>
bool is(const Token& t, const char* word) {
  std::size_t i = 0;
  for (; i < t.length && word[i] != '\0'; ++i) {
    if (upper(t.text[i]) != word[i]) {
      return false;
    }
  }
  return i == t.length && word[i] == '\0';
}

// Splits on spaces and tabs into at most kMaxWords tokens; says if there were more.
template <typename Token>
std::size_t tokenize(const char* line, std::size_t length, Token* tokens, bool& extra) {
  std::size_t count = 0;
  std::size_t i = 0;
  extra = false;
  while (i < length) {
    while (i < length && (line[i] == ' ' || line[i] == '\t')) {
      ++i;
    }
    if (i == length) {
      break;
    }
    const std::size_t start = i;
    while (i < length && line[i] != ' ' && line[i] != '\t') {
      ++i;
    }
    if (count == kMaxWords) {
      extra = true;
      break;
    }
    tokens[count++] = {line + start, i - start};
  }
  return count;
}

// The numbers after a cycle command's word, none, the leading ones it needs, or all of
// them, each in its range; a refusal is answered here and nothing is forwarded.
template <typename Token>
bool read_arguments(const CycleWord& c, const Token* t, std::size_t n, CycleArguments& out,
                    LinkTransmitter& tx) {
  out.count = n - 1;
  if (out.count != 0 && out.count != c.count && out.count != c.least) {
    tx.error(ErrorCode::syntax, c.count == 0 ? "takes no argument" : "wrong number of arguments");
    return false;
  }
  for (std::size_t i = 0; i < out.count; ++i) {
    if (!parse_float(t[i + 1].text, t[i + 1].length, out.value[i])) {
      tx.error(ErrorCode::bad_number, "bad number");
      return false;
    }
    if (!(out.value[i] >= c.arguments[i].low && out.value[i] <= c.arguments[i].high)) {
      tx.error(ErrorCode::out_of_range, "out of range");
      return false;
    }
  }
  return true;
}

}  // namespace

void Background::handle_line(const char* line, std::size_t length) {
  Token t[kMaxWords] = {};
  bool extra = false;
  const std::size_t n = tokenize(line, length, t, extra);
  if (n == 0) {
    return;  // an empty line is not a command
  }
  if (extra) {
    tx_.error(ErrorCode::syntax, "too many words");
    return;
  }
  if (!dispatch_cycle_command(t, n) && !dispatch_switch(t, n) && !dispatch_verb(t, n)) {
    tx_.error(ErrorCode::unknown_command, "unknown command");
  }
}

bool Background::dispatch_cycle_command(const Token* t, std::size_t n) {
  for (const CycleWord& c : kCycleWords) {
    if (is(t[0], c.word)) {
      CycleArguments arguments{};
      if (read_arguments(c, t, n, arguments, tx_)) {
        relay_.forward(c.command, arguments, io_.clock, tx_);
      }
      return true;
    }
  }
  return false;
}

bool Background::dispatch_switch(const Token* t, std::size_t n) {
  for (const Switch& s : kSwitches) {
    if (is(t[0], s.word)) {
      if (n == 2 && (is(t[1], "ON") || is(t[1], "OFF"))) {
        (this->*s.run)(is(t[1], "ON"));
      } else {
        tx_.error(ErrorCode::syntax, "expects ON or OFF");
      }
      return true;
    }
  }
  return false;
}

bool Background::dispatch_verb(const Token* t, std::size_t n) {
  for (const Verb& v : kVerbs) {
    if (is(t[0], v.word)) {
      if (n != v.words) {
        tx_.error(ErrorCode::syntax, "wrong number of arguments");
      } else {
        (this->*v.run)(t);
      }
      return true;
    }
  }
  return false;
}

void Background::on_version(const Token* /*t*/) {
  tx_.ok(kVersion);
}
void Background::on_ping(const Token* /*t*/) {
  tx_.ok("pong");
}
void Background::on_status(const Token* /*t*/) {
  send_status(status_, latest_record_, parameters_.config(), tx_);
}
void Background::on_faults(const Token* /*t*/) {
  send_faults(status_.faults, tx_);
}
void Background::on_params(const Token* /*t*/) {
  listing_.start_parameters(tx_);
}
void Background::on_log(const Token* /*t*/) {
  listing_.start_log(log_, tx_);
}
void Background::on_get(const Token* t) {
  parameters_.get(t[1].text, t[1].length, tx_);
}
void Background::on_set(const Token* t) {
  parameters_.set(t[1].text, t[1].length, t[2].text, t[2].length, tx_);
}
void Background::on_override(const Token* t) {
  constexpr const char* kOverride = "feed_override_percent";
  parameters_.set(kOverride, length_of(kOverride), t[1].text, t[1].length, tx_);
}
void Background::on_save(const Token* /*t*/) {
  parameters_.save(status_.state, tx_);
}
void Background::on_defaults(const Token* /*t*/) {
  parameters_.defaults(tx_);
}

void Background::on_monitor(bool on) {
  constexpr const char* kMonitor = "monitor_only";
  parameters_.set(kMonitor, length_of(kMonitor), on ? "1" : "0", 1, tx_);
}
void Background::on_telemetry(bool on) {
  telemetry_on_ = on;
  tx_.ok(on ? "telemetry on" : "telemetry off");
}
void Background::on_remote(bool on) {
  ends_.remote_control.store(on);
  tx_.ok(on ? "remote on" : "remote off");
}

}  // namespace firmware

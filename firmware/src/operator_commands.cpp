// The operator link's commands (docs/protocol.md): parsing a line and answering it.
#include "firmware/operator_commands.hpp"
#include "firmware/firmware.hpp"
#include "firmware/parameter_table.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

struct Token {
  const char* text;
  std::size_t length;
};

// Splits on spaces and tabs into at most kMax tokens; reports if there were more.
template <std::size_t kMax>
std::size_t tokenize(const char* line, std::size_t length, Token (&tokens)[kMax], bool& extra) {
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
    if (count == kMax) {
      extra = true;
      break;
    }
    tokens[count++] = {line + start, i - start};
  }
  return count;
}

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

bool is(const Token& t, const char* word) {
  std::size_t i = 0;
  for (; i < t.length && word[i] != '\0'; ++i) {
    if (upper(t.text[i]) != word[i]) {
      return false;
    }
  }
  return i == t.length && word[i] == '\0';
}

struct CycleWord {
  const char* word;
  CycleCommand command;
};

constexpr CycleWord kCycleWords[] = {
    {"LOADED", CycleCommand::log_loaded},
    {"START", CycleCommand::start},
    {"STOP", CycleCommand::stop},
    {"HOLD", CycleCommand::hold},
    {"RESUME", CycleCommand::resume},
    {"NEXT", CycleCommand::next_board},
    {"DONE", CycleCommand::last_board},
    {"HOME", CycleCommand::home},
    {"RESET", CycleCommand::reset},
    {"BACKUP", CycleCommand::to_backup},
    {"COMPUTER", CycleCommand::to_computer},
};

bool at_rest(CycleState s) {
  return s == CycleState::idle || s == CycleState::set_next_board || s == CycleState::stopped ||
         s == CycleState::backup;
}

}  // namespace

void Firmware::handle_get(const char* name, std::size_t name_length) {
  const int index = find_parameter(name, name_length);
  if (index < 0) {
    reply_error(ErrorCode::unknown_parameter, "unknown parameter");
    return;
  }
  const ParameterInfo& p = kParameters[index];
  char text[96];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(bg_config_)).character(' ').text(p.unit);
  reply_ok(w.data());
}

void Firmware::handle_set(const char* name, std::size_t name_length, const char* value,
                          std::size_t value_length) {
  const int index = find_parameter(name, name_length);
  if (index < 0) {
    reply_error(ErrorCode::unknown_parameter, "unknown parameter");
    return;
  }
  const ParameterInfo& p = kParameters[index];
  float v = 0.0F;
  if (!parse_float(value, value_length, v)) {
    reply_error(ErrorCode::bad_number, "bad number");
    return;
  }
  Config candidate = bg_config_;
  const ConfigError assigned = assign(p, candidate, v);
  if (assigned != ConfigError::none) {
    char text[96];
    TextWriter w(text, sizeof(text));
    w.text(assigned == ConfigError::not_integer ? "not a whole number: " : "out of range: ")
        .text(p.name)
        .text(" in [")
        .number(p.minimum)
        .text(", ")
        .number(p.maximum)
        .character(']');
    reply_error(ErrorCode::out_of_range, w.data());
    return;
  }
  const ConfigCheck check = validate(candidate);
  if (check.error != ConfigError::none) {
    reply_error(ErrorCode::inconsistent, check.error == ConfigError::inconsistent_kj
                                             ? "inconsistent with kj_min < kj_initial < kj_max"
                                             : "inconsistent with the other feeds");
    return;
  }
  // The same value again needs no rebuild: the table in use is already built for it.
  if (p.takes == Takes::retune && p.field.word(candidate) != p.field.word(bg_config_)) {
    // Build the spare tuner; only a table that builds replaces the one in use.
    const std::uint32_t spare = 1U - active_tuner_.load(std::memory_order_acquire);
    if (tuners_[spare].configure(tuner_config(candidate)) != control::TunerError::none) {
      reply_error(ErrorCode::out_of_range, "the tuner cannot be built with that value");
      return;
    }
    active_tuner_.store(spare, std::memory_order_release);
  }
  bg_config_ = candidate;
  publish_config();
  char text[96];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(candidate));
  reply_ok(w.data());
}

void Firmware::handle_line(const char* line, std::size_t length) {
  Token t[3];
  bool extra = false;
  const std::size_t n = tokenize(line, length, t, extra);
  if (n == 0) {
    return;  // an empty line is not a command
  }
  if (extra) {
    reply_error(ErrorCode::syntax, "too many words");
    return;
  }
  for (const CycleWord& c : kCycleWords) {
    if (is(t[0], c.word)) {
      if (n != 1) {
        reply_error(ErrorCode::syntax, "takes no argument");
      } else {
        forward_command(c.command);
      }
      return;
    }
  }
  const auto on_off = [&](bool& out) {
    if (n == 2 && (is(t[1], "ON") || is(t[1], "OFF"))) {
      out = is(t[1], "ON");
      return true;
    }
    reply_error(ErrorCode::syntax, "expects ON or OFF");
    return false;
  };
  if (is(t[0], "VERSION") && n == 1) {
    reply_ok(kVersion);
  } else if (is(t[0], "PING") && n == 1) {
    reply_ok("pong");
  } else if (is(t[0], "STATUS") && n == 1) {
    send_status();
  } else if (is(t[0], "FAULTS") && n == 1) {
    send_faults();
  } else if (is(t[0], "PARAMS") && n == 1) {
    send_params();
  } else if (is(t[0], "LOG") && n == 1) {
    send_log();
  } else if (is(t[0], "GET") && n == 2) {
    handle_get(t[1].text, t[1].length);
  } else if (is(t[0], "SET") && n == 3) {
    handle_set(t[1].text, t[1].length, t[2].text, t[2].length);
  } else if (is(t[0], "OVERRIDE") && n == 2) {
    constexpr const char* kOverride = "feed_override_percent";
    handle_set(kOverride, length_of(kOverride), t[1].text, t[1].length);
  } else if (is(t[0], "MONITOR")) {
    bool on = false;
    if (on_off(on)) {
      constexpr const char* kMonitor = "monitor_only";
      handle_set(kMonitor, length_of(kMonitor), on ? "1" : "0", 1);
    }
  } else if (is(t[0], "TELEMETRY")) {
    if (on_off(telemetry_on_)) {
      reply_ok(telemetry_on_ ? "telemetry on" : "telemetry off");
    }
  } else if (is(t[0], "REMOTE")) {
    bool on = false;
    if (on_off(on)) {
      remote_control_.store(on, std::memory_order_release);
      reply_ok(on ? "remote on" : "remote off");
    }
  } else if (is(t[0], "SAVE") && n == 1) {
    if (!at_rest(bg_status_.state)) {
      reply_error(ErrorCode::wrong_state, "save only with the carriage at rest");
      return;
    }
    store_writes_.fetch_add(1U, std::memory_order_release);  // odd: the CPU may stall
    const StoreOutcome o = storage_.save(bg_config_);
    store_writes_.fetch_add(1U, std::memory_order_release);
    if (o == StoreOutcome::saved) {
      char text[48];
      TextWriter w(text, sizeof(text));
      w.text("saved sequence=").unsigned_integer(storage_.sequence());
      reply_ok(w.data());
    } else {
      reply_error(ErrorCode::storage, "parameter store write failed; the previous copy is kept");
    }
  } else if (is(t[0], "DEFAULTS") && n == 1) {
    const std::uint32_t spare = 1U - active_tuner_.load(std::memory_order_acquire);
    if (tuners_[spare].configure(tuner_config(Config{})) == control::TunerError::none) {
      active_tuner_.store(spare, std::memory_order_release);
    }
    bg_config_ = Config{};
    publish_config();
    reply_ok("defaults");
  } else {
    const bool known = is(t[0], "VERSION") || is(t[0], "PING") || is(t[0], "STATUS") ||
                       is(t[0], "FAULTS") || is(t[0], "PARAMS") || is(t[0], "LOG") ||
                       is(t[0], "GET") || is(t[0], "SET") || is(t[0], "OVERRIDE") ||
                       is(t[0], "SAVE") || is(t[0], "DEFAULTS");
    reply_error(known ? ErrorCode::syntax : ErrorCode::unknown_command,
                known ? "wrong number of arguments" : "unknown command");
  }
}

}  // namespace firmware

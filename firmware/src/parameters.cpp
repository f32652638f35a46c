#include "firmware/parameters.hpp"

#include "firmware/derived_config.hpp"
#include "firmware/faults.hpp"
#include "firmware/parameter_table.hpp"
#include "firmware/text.hpp"

namespace firmware {
namespace {

bool at_rest(CycleState s) {
  return s == CycleState::idle || s == CycleState::set_next_board || s == CycleState::stopped ||
         s == CycleState::backup;
}

}  // namespace

std::uint32_t Parameters::start() {
  std::uint32_t faults = 0;
  const LoadResult loaded = storage_.load();
  boot_ = loaded.outcome;
  config_ = loaded.outcome == StoreOutcome::loaded ? loaded.config : Config{};
  if (loaded.outcome == StoreOutcome::corrupt || loaded.outcome == StoreOutcome::unavailable) {
    faults |= bit(Fault::parameters_defaulted);
  }
  if (loaded.other_copy_damaged) {
    faults |= bit(Fault::parameter_copy_damaged);  // no silent loss of redundancy
  }
  if (ends_.tuners.rebuild(tuner_for(config_)) != control::TunerError::none) {
    config_ = Config{};
    faults |= bit(Fault::parameters_defaulted);
    ends_.tuners.rebuild(tuner_for(config_));
  }
  publish();
  return faults;
}

control::SelfTunerConfig<float> Parameters::tuner_for(const Config& c) const {
  Config effective = c;
  if (c.identify_lags && identified_load_lag_s_ > 0.0F) {
    effective.load_time_constant_s = identified_load_lag_s_;
    effective.speed_loop_time_constant_s = identified_speed_lag_s_;
  }
  return tuner_config(effective);
}

void Parameters::adopt_lags(float load_lag_s, float speed_lag_s) {
  if (!config_.identify_lags || !(load_lag_s > 0.0F) || !(speed_lag_s > 0.0F)) {
    return;
  }
  const float built_load_s =
      identified_load_lag_s_ > 0.0F ? identified_load_lag_s_ : config_.load_time_constant_s;
  const float built_speed_s =
      identified_speed_lag_s_ > 0.0F ? identified_speed_lag_s_ : config_.speed_loop_time_constant_s;
  const auto moved = [](float now, float built) {
    return control::abs(now - built) > kLagChange * built;
  };
  if (!moved(load_lag_s, built_load_s) && !moved(speed_lag_s, built_speed_s)) {
    return;
  }
  Config effective = config_;
  effective.load_time_constant_s = load_lag_s;
  effective.speed_loop_time_constant_s = speed_lag_s;
  if (ends_.tuners.rebuild(tuner_config(effective)) == control::TunerError::none) {
    identified_load_lag_s_ = load_lag_s;
    identified_speed_lag_s_ = speed_lag_s;
  }
}

void Parameters::publish() {
  ends_.config.publish({config_, fast_limits(config_)});
}

void Parameters::get(const char* name, std::size_t name_length, LinkTransmitter& tx) const {
  const int index = find_parameter(name, name_length);
  if (index < 0) {
    tx.error(ErrorCode::unknown_parameter, "unknown parameter");
    return;
  }
  const ParameterInfo& p = kParameters[index];
  char text[96];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(config_)).character(' ').text(p.unit);
  tx.ok(w.data());
}

void Parameters::refuse_range(const ParameterInfo& p, ConfigError error,
                              LinkTransmitter& tx) const {
  char text[96];
  TextWriter w(text, sizeof(text));
  w.text(error == ConfigError::not_integer ? "not a whole number: " : "out of range: ")
      .text(p.name)
      .text(" in [")
      .number(p.minimum)
      .text(", ")
      .number(p.maximum)
      .character(']');
  tx.error(ErrorCode::out_of_range, w.data());
}

void Parameters::set(const char* name, std::size_t name_length, const char* value,
                     std::size_t value_length, LinkTransmitter& tx) {
  const int index = find_parameter(name, name_length);
  if (index < 0) {
    tx.error(ErrorCode::unknown_parameter, "unknown parameter");
    return;
  }
  const ParameterInfo& p = kParameters[index];
  float v = 0.0F;
  if (!parse_float(value, value_length, v)) {
    tx.error(ErrorCode::bad_number, "bad number");
    return;
  }
  Config candidate = config_;
  const ConfigError assigned = assign(p, candidate, v);
  if (assigned != ConfigError::none) {
    refuse_range(p, assigned, tx);
    return;
  }
  const ConfigCheck check = validate(candidate);
  if (check.error != ConfigError::none) {
    tx.error(ErrorCode::inconsistent, check.error == ConfigError::inconsistent_kj
                                          ? "inconsistent with kj_min < kj_initial < kj_max"
                                          : "inconsistent with the other feeds");
    return;
  }
  // The same value again needs no rebuild: the table in use is already built for it.
  // Only a table that builds replaces the one in use.
  if (p.takes == Takes::retune && p.field.word(candidate) != p.field.word(config_) &&
      ends_.tuners.rebuild(tuner_for(candidate)) != control::TunerError::none) {
    tx.error(ErrorCode::out_of_range, "the tuner cannot be built with that value");
    return;
  }
  config_ = candidate;
  publish();
  char text[96];
  TextWriter w(text, sizeof(text));
  w.text(p.name).character('=').number(p.field.get(config_));
  tx.ok(w.data());
}

void Parameters::save(CycleState state, LinkTransmitter& tx) {
  if (!at_rest(state)) {
    tx.error(ErrorCode::wrong_state, "save only with the carriage at rest");
    return;
  }
  ends_.store_writes.increment();  // odd: the CPU may stall
  const StoreOutcome o = storage_.save(config_);
  ends_.store_writes.increment();
  if (o != StoreOutcome::saved) {
    tx.error(ErrorCode::storage, "parameter store write failed; the previous copy is kept");
    return;
  }
  char text[48];
  TextWriter w(text, sizeof(text));
  w.text("saved sequence=").unsigned_integer(storage_.sequence());
  tx.ok(w.data());
}

void Parameters::defaults(LinkTransmitter& tx) {
  ends_.tuners.rebuild(tuner_for(Config{}));
  config_ = Config{};
  publish();
  tx.ok("defaults");
}

}  // namespace firmware

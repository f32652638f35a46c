// The background's parameters: the staged configuration, its store, and the tuner tables
// built for it. Every change the operator link makes is validated here, built into a
// spare tuner where it needs one, and then published to both loops in one piece.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/link_transmitter.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/parameter_storage.hpp"
#include "firmware/parameter_table.hpp"
#include "hal/parameter_store.hpp"

namespace firmware {

class Parameters {
 public:
  struct Ends {
    DoubleBuffer<PublishedConfig>::Writer config;
    TunerBank::Builder tuners;
    Signal<std::uint32_t>::Writer store_writes;
  };

  Parameters(hal::ParameterStore& store, const Ends& ends) : storage_(store), ends_(ends) {}

  // The stored copy loaded (or the defaults), its tuner built and the configuration
  // published. Returns the start-up faults: parameters_defaulted, parameter_copy_damaged.
  std::uint32_t start();

  // The operator link's parameter commands, each answered on `tx`.
  void get(const char* name, std::size_t name_length, LinkTransmitter& tx) const;
  void set(const char* name, std::size_t name_length, const char* value, std::size_t value_length,
           LinkTransmitter& tx);
  // Only with the carriage at rest (`state`): a flash erase can stall the CPU.
  void save(CycleState state, LinkTransmitter& tx);
  void defaults(LinkTransmitter& tx);
  // What the 40 ms loop has identified of the saw (machine_identifier.hpp). With
  // identify_lags on, the tuner is rebuilt for T_j and T_N as identified once either
  // moves by more than kLagChange from what the tuner in use was built with; the
  // configured values are then only the starting point. A table that does not build
  // leaves the one in use.
  void adopt_lags(float load_lag_s, float speed_lag_s);
  static constexpr float kLagChange = 0.02F;

  const Config& config() const { return config_; }
  StoreOutcome boot_outcome() const { return boot_; }

 private:
  void refuse_range(const ParameterInfo& p, ConfigError error, LinkTransmitter& tx) const;
  void publish();
  // The tuner's configuration for c: its lags as identified when c says so.
  control::SelfTunerConfig<float> tuner_for(const Config& c) const;

  Config config_{};
  float identified_load_lag_s_ = 0.0F;  // 0: none adopted
  float identified_speed_lag_s_ = 0.0F;
  ParameterStorage storage_;
  StoreOutcome boot_ = StoreOutcome::unavailable;
  Ends ends_;
};

}  // namespace firmware

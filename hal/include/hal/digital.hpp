// Digital inputs and outputs as logical states. Opto stages and NC contacts invert, so
// each pin has a polarity: the implementation maps active/inactive to the electrical
// level through it, and the board file says which polarity each pin has.
#pragma once

#include <cstdint>

#include "hal/status.hpp"

namespace hal {

enum class State : std::uint8_t { inactive, active };
enum class Level : std::uint8_t { low, high };
enum class Polarity : std::uint8_t { active_high, active_low };

constexpr Level to_level(State state, Polarity polarity) {
  const bool high = (state == State::active) == (polarity == Polarity::active_high);
  return high ? Level::high : Level::low;
}

constexpr State to_state(Level level, Polarity polarity) {
  const bool active = (level == Level::high) == (polarity == Polarity::active_high);
  return active ? State::active : State::inactive;
}

class DigitalOutput {
 public:
  Status set_state(State state) { return do_set_state(state); }
  Status set_active() { return set_state(State::active); }
  Status set_inactive() { return set_state(State::inactive); }

 protected:
  DigitalOutput() = default;
  ~DigitalOutput() = default;

 private:
  virtual Status do_set_state(State state) = 0;
};

class DigitalInput {
 public:
  Result<State> state() { return do_state(); }

 protected:
  DigitalInput() = default;
  ~DigitalInput() = default;

 private:
  virtual Result<State> do_state() = 0;
};

}  // namespace hal

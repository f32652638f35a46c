// The fixture of the supervisor and fault tests (supervisor_*_test.cpp, faults_test.cpp):
// the firmware on the virtual sawmill, driven as an operator would, with the helpers that
// time a reaction against its budget, count ticks, shift the loops' deadlines and keep the
// operator link alive.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "board/sim/sim_board.hpp"
#include "firmware/faults.hpp"
#include "firmware/firmware.hpp"
#include "sim_firmware.hpp"

namespace saw::test {

using firmware::CycleState;
using firmware::Fault;
using firmware::Reaction;

inline constexpr double kPeriodMs = 5.0;

inline double ms(float seconds) {
  return static_cast<double>(seconds) * 1000.0;
}

template <typename Base>
class SupervisorFixture : public Base {
 protected:
  void SetUp() override { sim_.ready_to_start(); }

  // Drives the cycle into `state` as an operator would:
  // START and wait (the cut a metre into the log), HOLD in the cut, DONE at the entry for
  // the return to loading, STOP in the approach, BACKUP for the backup.
  void run_to(CycleState state) {
    if (state == CycleState::idle) {
      return;
    }
    if (state == CycleState::backup) {
      ASSERT_EQ(sim_.command("BACKUP"), "OK");
      wait_for(state);
      return;
    }
    ASSERT_EQ(sim_.command("START"), "OK");
    switch (state) {
      case CycleState::return_to_loading:
        wait_for(CycleState::set_next_board);
        ASSERT_EQ(sim_.command("DONE"), "OK");
        break;
      case CycleState::hold:
        wait_for(CycleState::cut);
        ASSERT_EQ(sim_.command("HOLD"), "OK");
        break;
      case CycleState::stopped:
        wait_for(CycleState::approach);
        ASSERT_EQ(sim_.command("STOP"), "OK");
        break;
      default:
        break;
    }
    wait_for(state);
  }
  void wait_for(CycleState s) {
    ASSERT_TRUE(sim_.run_until(
        [&] {
          return sim_.state() == s &&
                 (s != CycleState::cut || sim_.plant().truth().cut_position_m > 1.0);
        },
        60.0))
        << "never reached " << firmware::name(s) << ", in " << firmware::name(sim_.state());
  }

  bool latched(Fault f) const { return (sim_.firmware().status().faults & firmware::bit(f)) != 0U; }
  bool any_fault() const { return sim_.firmware().status().faults != 0U; }
  bool computer_selected() const { return sim_.board().outputs().computer_selected; }
  bool drive_released() const {
    const auto c = sim_.board().outputs();
    return !c.drive_forward && !c.drive_reverse;
  }
  // Milliseconds until `reaction` holds, at most `limit_ms`; -1 if it never does.
  int ms_until(const std::function<bool()>& reaction, int limit_ms) {
    for (int t = 0; t <= limit_ms; ++t) {
      if (reaction()) {
        return t;
      }
      sim_.run_for_ms(1);
    }
    return -1;
  }
  static double budget_ms(Fault f, double extra_ms = 0.0) {
    return firmware::info(f).latency_periods * kPeriodMs + kPeriodMs + extra_ms;
  }

  std::uint64_t speed_ticks() { return sim_.board().speed_loop_timer().fired(); }
  // Runs until `n` more 5 ms ticks have run (the fakes are read once per tick).
  void run_ticks(std::uint64_t n) {
    const std::uint64_t until = speed_ticks() + n;
    while (speed_ticks() < until) {
      sim_.run_for_ms(1);
    }
  }
  // Runs to just after a 40 ms tick, which runs just after the 5 ms tick due with it.
  void run_to_load_tick() {
    const std::uint64_t fired = sim_.board().load_loop_timer().fired();
    while (sim_.board().load_loop_timer().fired() == fired) {
      sim_.run_for_ms(1);
    }
  }
  void start_speed_timer() {
    ASSERT_EQ(
        sim_.board().speed_loop_timer().start(
            firmware::kSpeedPeriod,
            {[](void* f) { static_cast<firmware::Firmware*>(f)->speed_tick(); }, &sim_.firmware()}),
        hal::Status::ok);
  }
  void start_load_timer() {
    ASSERT_EQ(
        sim_.board().load_loop_timer().start(
            firmware::kLoadPeriod,
            {[](void* f) { static_cast<firmware::Firmware*>(f)->load_tick(); }, &sim_.firmware()}),
        hal::Status::ok);
  }
  // Both loops held off for `gap_ms` after a coinciding pair of ticks, then restarted
  // together, in phase: the next 5 ms tick comes gap_ms + 5 ms after the last, and every
  // 40 ms tick still finds exactly one new window.
  void shift_both_loops(hal::Duration gap) {
    run_to_load_tick();
    sim_.board().speed_loop_timer().stop();
    sim_.board().load_loop_timer().stop();
    sim_.board().advance(gap);
    start_speed_timer();
    start_load_timer();
  }
  // An empty line every 50 ms: the remote host's link stays alive without replies.
  void keep_link_alive(bool alive) {
    if (!alive) {
      sim_.on_step(nullptr);
      return;
    }
    auto since_ms = std::make_shared<int>(0);
    sim_.on_step([this, since_ms] {
      if (++*since_ms >= 50) {
        *since_ms = 0;
        sim_.inject({'\n'});
      }
    });
  }
  std::string set(const std::string& name, const std::string& value) {
    return sim_.command("SET " + name + " " + value);
  }
  double tach_reading() { return sim_.plant().measured(plant_sim::AnalogSignal::tachometer); }

  SimFirmware sim_{paper_scenario()};
};

using Supervisor = SupervisorFixture<testing::Test>;

inline std::string state_name(const testing::TestParamInfo<CycleState>& param_info) {
  return firmware::name(param_info.param);
}

}  // namespace saw::test

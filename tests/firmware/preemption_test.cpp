// The 40 ms tick preempted by the 5 ms tick, acted out on the simulated board: at a
// clock read inside the 40 ms handler the test lets 5 ms pass, so the next 5 ms tick runs
// in the middle of the 40 ms one, as the interrupt priorities allow on the MCU. The
// firmware reads the clock where its 40 ms tick starts and where it ends, so both places
// are exercised. The cut must come out as it does without preemption: the hand-over of
// the window, the feed and the configuration is race-free (docs/firmware.md).
#include <gtest/gtest.h>

#include <cmath>

#include "sim_firmware.hpp"

namespace {

using saw::test::SimFirmware;

struct CutResult {
  bool completed = false;
  std::uint32_t faults = 0;
  double rms_error_a = 0.0;
  int preemptions = 0;
};

// Runs the paper's log from START to the return; preempt_at_read picks which clock read
// of each 40 ms tick is preempted (0: none, 1: the first, 2: the second).
CutResult cut_paper_log(int preempt_at_read) {
  SimFirmware sim(saw::test::paper_scenario());
  sim.ready_to_start();
  auto& board = sim.board();
  CutResult result;
  int reads_in_this_tick = 0;
  std::uint64_t tick_seen = 0;
  bool preempting = false;
  board.sim_clock().on_read([&] {
    auto& load = board.load_loop_timer();
    if (preempting || !load.in_handler() || board.speed_loop_timer().in_handler()) {
      return;
    }
    if (load.fired() != tick_seen) {
      tick_seen = load.fired();
      reads_in_this_tick = 0;
    }
    if (++reads_in_this_tick == preempt_at_read) {
      preempting = true;
      const auto before = board.speed_loop_timer().fired();
      board.advance(hal::Duration::milliseconds(5));  // the 5 ms tick fires in here
      result.preemptions += static_cast<int>(board.speed_loop_timer().fired() - before);
      preempting = false;
    }
  });
  EXPECT_EQ(sim.command("START"), "OK");
  double sum = 0.0;
  double weight = 0.0;
  double last_x = 0.0;
  sim.on_step([&] {
    const auto& t = sim.plant().truth();
    if (t.cut_position_m > 0.35 && t.cut_position_m < 3.9 && t.cut_position_m > last_x) {
      const double e = t.load_current_a - 17.9;
      sum += e * e * (t.cut_position_m - last_x);
      weight += t.cut_position_m - last_x;
    }
    last_x = std::max(last_x, t.cut_position_m);
  });
  result.completed =
      sim.run_until([&] { return sim.state() == firmware::CycleState::set_next_board; }, 60.0);
  result.faults = sim.firmware().status().faults;
  result.rms_error_a = weight > 0.0 ? std::sqrt(sum / weight) : 0.0;
  sim.on_step(nullptr);
  board.sim_clock().on_read(nullptr);
  return result;
}

TEST(Preemption, TheCutIsTheSameWhenEvery40msTickIsPreempted) {
  const CutResult plain = cut_paper_log(0);
  ASSERT_TRUE(plain.completed);
  EXPECT_EQ(plain.preemptions, 0);
  for (int at_read : {1, 2}) {
    const CutResult preempted = cut_paper_log(at_read);
    EXPECT_TRUE(preempted.completed) << "preempted at read " << at_read;
    EXPECT_EQ(preempted.faults, 0U) << "preempted at read " << at_read;
    // Every 40 ms tick of a 20 s run was preempted once.
    EXPECT_GT(preempted.preemptions, 400) << "preempted at read " << at_read;
    // The 40 ms work now sees the plant 5 ms later, so the loop is not bit-identical;
    // it must regulate as well.
    EXPECT_NEAR(preempted.rms_error_a, plain.rms_error_a, 0.15 * plain.rms_error_a + 0.05)
        << "preempted at read " << at_read;
  }
}

}  // namespace

// The 5 ms loop's knot watch, end to end on paper-fig6: the carriage starts braking for
// the 1.8x knot inside the window whose mains cycles first show it, before the 40 ms
// loop has seen that window, within 20 ms of the knot's entry; without the back-off it
// does not. The same on the
// transducer's samples (load_measure 1), which show it later and smaller.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim_firmware.hpp"

namespace {

using firmware::CycleState;

struct Window {
  std::uint32_t number;
  double cut_position_m;
  double reference_m_min;
  double mains_current_a;
  double transducer_current_a;  // the window's mean
};

// The cut's windows, one record per window.
std::vector<Window> cut_windows(const std::vector<std::string>& settings) {
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.ready_to_start();
  for (const auto& setting : settings) {
    EXPECT_EQ(sim.command("SET " + setting).rfind("OK", 0), 0U);
  }
  EXPECT_EQ(sim.command("START"), "OK");
  std::vector<Window> windows;
  sim.on_step([&] {
    const firmware::TickWindow& w = sim.window();
    if (w.state == CycleState::cut && (windows.empty() || windows.back().number != w.number)) {
      double transducer_a = 0.0;
      for (const auto& sample : w.samples) {
        transducer_a += static_cast<double>(sample.saw_current_a) / firmware::kTicksPerWindow;
      }
      windows.push_back(
          {w.number, static_cast<double>(w.cut_position_m),
           static_cast<double>(firmware::m_min_from_rpm(w.speed_reference_rpm, 0.00098F)),
           static_cast<double>(w.mains.current_a), transducer_a});
    }
  });
  EXPECT_TRUE(sim.run_until([&] { return sim.state() == CycleState::tail_stop; }, 60.0));
  return windows;
}

// Past 1.1 m into the cut, the first window whose current rose by more than rise_a over
// the last one's: the knot's at 1.2 m (the log's taper moves the current by 0.01 A a
// window, the transducer's noise its window's mean by 0.07 A).
std::size_t knot_window(const std::vector<Window>& windows, double Window::*current,
                        double rise_a) {
  for (std::size_t i = 1; i < windows.size(); ++i) {
    if (windows[i].cut_position_m > 1.1 && windows[i].*current > windows[i - 1].*current + rise_a) {
      return i;
    }
  }
  return windows.size();
}

TEST(KnotWatch, TheCarriageBrakesInTheWindowThatFirstShowsTheKnot) {
  const auto with = cut_windows({});
  const std::size_t k = knot_window(with, &Window::mains_current_a, 1.5);
  ASSERT_LT(k, with.size());
  // By the end of that window the reference has fallen by what 10 ms or more of
  // braking gives (2.5 m/s^2 is 1.5 m/min in 10 ms).
  EXPECT_LT(with[k].reference_m_min, with[k - 1].reference_m_min - 1.5)
      << with[k - 1].reference_m_min << " -> " << with[k].reference_m_min;

  const auto without = cut_windows({"backoff_margin 0"});
  const std::size_t j = knot_window(without, &Window::mains_current_a, 1.5);
  ASSERT_LT(j, without.size());
  EXPECT_GT(without[j].reference_m_min, without[j - 1].reference_m_min - 0.5);
}

TEST(KnotWatch, OnTheWaveformTheDriveBrakesWithinTwentyMillisecondsOfTheKnot) {
  // The half cycles show the knot a tick or two after it enters; two in a row take it.
  // On the plant's truth: from the blade meeting the knot at 1.2 m to the armature
  // current past -10 A, braking (measured 16 ms; a whole cycle and its pair took 25).
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.ready_to_start();
  ASSERT_EQ(sim.command("START"), "OK");
  double entered_s = -1.0;
  double braking_s = -1.0;
  sim.on_step([&] {
    const auto& t = sim.plant().truth();
    if (entered_s < 0.0 && t.cut_position_m >= 1.2) {
      entered_s = t.time_s;
    }
    if (entered_s >= 0.0 && braking_s < 0.0 && t.armature_current_a < -10.0) {
      braking_s = t.time_s;
    }
  });
  ASSERT_TRUE(sim.run_until([&] { return braking_s >= 0.0; }, 60.0));
  EXPECT_LT(braking_s - entered_s, 0.020);
  EXPECT_GT(braking_s - entered_s, 0.005);  // a tick and the current loop's lag at least
}

TEST(KnotWatch, OnTheTransducerTheCarriageBrakesInTheWindowThatFirstShowsTheKnot) {
  // Through the transducer's lag the first window shows a rise of 0.5 A (2.6 A the
  // next): the watch on its 5 ms samples brakes within it, where the 40 ms loop's
  // answer to it comes only in the window after.
  const auto with = cut_windows({"load_measure 1"});
  const std::size_t k = knot_window(with, &Window::transducer_current_a, 0.3);
  ASSERT_LT(k, with.size());
  EXPECT_LT(with[k].reference_m_min, with[k - 1].reference_m_min - 1.0)
      << with[k - 1].reference_m_min << " -> " << with[k].reference_m_min;

  const auto without = cut_windows({"load_measure 1", "backoff_margin 0"});
  const std::size_t j = knot_window(without, &Window::transducer_current_a, 0.3);
  ASSERT_LT(j, without.size());
  EXPECT_GT(without[j].reference_m_min, without[j - 1].reference_m_min - 0.5);
}

}  // namespace

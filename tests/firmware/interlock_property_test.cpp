// Property test: over 10^5 random sequences of operator commands and input events on
// the virtual sawmill, forward and reverse are never asserted together, the direction
// never changes while the carriage moves, and the entry feed never exceeds its limit.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "sim_firmware.hpp"

namespace {

using firmware::CycleState;

#ifdef SAW_SANITIZED
constexpr int kSequences = 10000;  // the sanitizer build is ten times slower
#else
constexpr int kSequences = 100000;
#endif

constexpr double kStillRpm = 5.0;        // standstill threshold (3 rpm) plus the measurement
constexpr double kEntryFeedLimit = 8.0;  // m/min
constexpr double kDeadTimeS = 0.2;

class Properties {
 public:
  explicit Properties(saw::test::SimFirmware& sim) : sim_(sim) {}

  void check() {
    ++checks_;
    check_directions();
    check_entry_feed();
    ++states_[sim_.state()];
  }

  long checks_ = 0;
  long both_ = 0;
  long against_motion_ = 0;
  long reversals_ = 0;
  long reversal_while_moving_ = 0;
  long entry_checks_ = 0;
  long entry_over_ = 0;
  std::map<CycleState, long> states_;

 private:
  void check_directions() {
    const auto c = sim_.board().outputs();
    const auto& t = sim_.plant().truth();
    const double now = t.time_s;
    if (c.drive_forward && c.drive_reverse) {
      ++both_;
    }
    if (std::abs(t.speed_rpm) >= kStillRpm) {
      last_moving_s_ = now;
    }
    // A direction that comes on must find the carriage still or moving its way, and a
    // reversal must have had standstill for the dead time since the other went off.
    // While the backup drives, the operator may reverse as he likes: the computer's
    // record of its last direction starts afresh when it takes over.
    if (!c.computer_selected) {
      last_engaged_ = -1;
    }
    for (int d = 0; d < 2; ++d) {
      const bool on = d == 0 ? c.drive_forward : c.drive_reverse;
      if (on && !was_on_[d] && c.computer_selected) {
        on_engaged(d, t.speed_rpm, now);
      }
      if (!on && was_on_[d]) {
        released_at_s_[d] = now;
      }
      was_on_[d] = on;
    }
  }

  // Direction d (0 forward, 1 reverse) has just come on.
  void on_engaged(int d, double speed_rpm, double now) {
    const double against = d == 0 ? -speed_rpm : speed_rpm;
    if (against > kStillRpm) {
      ++against_motion_;
    }
    if (last_engaged_ == 1 - d) {
      ++reversals_;
      const double since_release = now - released_at_s_[1 - d];
      const double still_for = now - std::max(last_moving_s_, released_at_s_[1 - d]);
      const bool bad =
          std::abs(speed_rpm) >= kStillRpm || since_release < kDeadTimeS - 1e-3 || still_for < 0.0;
      if (bad && ++reversal_while_moving_ < 5) {
        std::printf("reversal at %.3f: speed %.1f released %.3f ago, still for %.3f, state %s\n",
                    now, speed_rpm, since_release, still_for, firmware::name(sim_.state()));
      }
    }
    last_engaged_ = d;
  }

  void check_entry_feed() {
    const auto& t = sim_.plant().truth();
    const double now = t.time_s;
    if (sim_.state() == CycleState::entry) {
      ++entry_checks_;
      if (t.feed_m_min > kEntryFeedLimit * 1.02 ||
          (sim_.window().state == CycleState::entry &&
           static_cast<double>(firmware::m_min_from_rpm(sim_.window().speed_reference_rpm,
                                                        0.00098F)) > kEntryFeedLimit + 1e-3)) {
        ++entry_over_;
        if (entry_over_ < 5) {
          std::printf("entry at %.3f: feed %.2f ref %.2f window %s pos %.3f\n", now, t.feed_m_min,
                      static_cast<double>(
                          firmware::m_min_from_rpm(sim_.window().speed_reference_rpm, 0.00098F)),
                      firmware::name(sim_.window().state), t.position_m);
        }
      }
    }
  }

  saw::test::SimFirmware& sim_;
  bool was_on_[2] = {false, false};
  int last_engaged_ = -1;
  double released_at_s_[2] = {-1e9, -1e9};
  double last_moving_s_ = 0.0;
};

TEST(InterlockProperty, RandomCommandsAndEventsNeverBreakTheInterlock) {
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.power_up();
  Properties p(sim);
  sim.on_step([&] { p.check(); });
  std::mt19937 rng(2026);
  const auto chance = [&](double probability) {
    return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < probability;
  };
  const char* commands[] = {"LOADED", "START", "STOP",  "HOLD",     "RESUME", "NEXT",
                            "DONE",   "HOME",  "RESET", "COMPUTER", "BACKUP"};
  // Commands that move the cycle forward come more often than those that interrupt it.
  std::discrete_distribution<int> weights({6, 8, 1, 1, 3, 6, 2, 4, 6, 5, 0.5});
  bool drive_faulted = false;
  for (int sequence = 0; sequence < kSequences; ++sequence) {
    const double roll = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    if (roll < 0.40) {
      sim.inject([&] {
        std::string line = commands[weights(rng)];
        line.push_back('\n');
        return std::vector<std::uint8_t>(line.begin(), line.end());
      }());
    } else if (roll < 0.44) {
      sim.plant().console().emergency_stop = !sim.plant().console().emergency_stop && chance(0.3);
    } else if (roll < 0.47) {
      drive_faulted = !drive_faulted && chance(0.3);
      sim.plant().drive().set_faulted(drive_faulted);
    } else if (roll < 0.55) {
      sim.plant().console().backup_direction = static_cast<int>(rng() % 3) - 1;
      sim.plant().console().backup_speed_rpm = std::uniform_real_distribution<double>(0, 600)(rng);
    } else if (roll < 0.60) {
      auto& fake = (rng() % 2 == 0) ? sim.board().tail_fake() : sim.board().log_face_fake();
      switch (rng() % 3) {
        case 0:
          fake.set_fault([](bool) { return true; });
          break;
        case 1:
          fake.set_fault([](bool) { return false; });
          break;
        default:
          fake.clear_fault();
          break;
      }
    }
    // Mostly short spells; now and then a long one, so whole cycles happen too.
    const int ms =
        chance(0.02) ? 1000 + static_cast<int>(rng() % 4000) : 5 + static_cast<int>(rng() % 60);
    sim.run_for_ms(ms);
  }
  std::printf("%ld checks, %ld reversals, %ld entry checks\n", p.checks_, p.reversals_,
              p.entry_checks_);
  EXPECT_EQ(p.both_, 0);
  EXPECT_EQ(p.against_motion_, 0);
  EXPECT_EQ(p.reversal_while_moving_, 0);
  EXPECT_EQ(p.entry_over_, 0);
  // The run was not vacuous: it went everywhere, reversed often, and entered many logs.
  EXPECT_GT(p.reversals_, kSequences / 1000);
  EXPECT_GT(p.entry_checks_, 1000);
  for (CycleState s : {CycleState::idle, CycleState::approach, CycleState::entry, CycleState::cut,
                       CycleState::tail_stop, CycleState::return_to_entry,
                       CycleState::set_next_board, CycleState::return_to_loading, CycleState::hold,
                       CycleState::stopping, CycleState::stopped, CycleState::backup}) {
    EXPECT_GT(p.states_[s], 0) << "never in " << firmware::name(s);
  }
}

}  // namespace

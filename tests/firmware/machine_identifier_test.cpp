// What the 40 ms loop identifies of the machine from its own moves: T_j at the entry,
// K_m and T_N on the approach; and what it keeps when a move says nothing.
#include "firmware/machine_identifier.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/speed_loop_design.hpp"

namespace {

using firmware::CycleState;
using firmware::MachineIdentifier;
using firmware::TickWindow;
using identification::FitStatus;

constexpr double kTickS = 0.005;

TickWindow window(CycleState state, bool cutting) {
  TickWindow w{};
  w.state = state;
  w.cutting = cutting;
  w.computer_in_control = true;
  return w;
}

// The entry: the load follows T dI/dt + I = K n from the face, which the blade reaches
// `face_s` into the first window in the wood. `windows` of them, then the cut.
void run_entry(MachineIdentifier& id, const firmware::Config& c, double lag_s, int windows,
               double face_s, CycleState after = CycleState::cut) {
  constexpr double kKj = 0.036;
  constexpr double kSpeedRpm = 136.0;
  double time_s = -face_s;
  for (int k = 0; k < windows; ++k) {
    double sum = 0.0;
    for (int j = 0; j < 8; ++j) {
      time_s += kTickS;
      sum += time_s > 0.0 ? kKj * kSpeedRpm * (1.0 - std::exp(-time_s / lag_s)) : 0.0;
    }
    id.observe(window(CycleState::entry, true), static_cast<float>(sum / 8.0),
               static_cast<float>(kSpeedRpm), c);
  }
  id.observe(window(after, after == CycleState::cut), 0.0F, 0.0F, c);
}

TEST(MachineIdentifier, StartsFromTheNominalValues) {
  MachineIdentifier id;
  firmware::Config c;
  id.start(c);
  EXPECT_FLOAT_EQ(id.lags().load_lag_s, c.load_time_constant_s);
  EXPECT_FLOAT_EQ(id.lags().speed_lag_s, c.speed_loop_time_constant_s);
  EXPECT_EQ(id.lags().load_fits, 0U);
}

TEST(MachineIdentifier, FindsTheLoadLagAtTheEntry) {
  for (const double lag_s : {0.08, 0.15, 0.30}) {
    MachineIdentifier id;
    firmware::Config c;
    id.start(c);
    run_entry(id, c, lag_s, 28, 0.013);
    ASSERT_EQ(id.lags().last_load, FitStatus::ok) << lag_s;
    EXPECT_EQ(id.lags().load_fits, 1U);
    // The window means stand in for the values at the windows' ends: 4 % at 2 windows.
    EXPECT_NEAR(id.lags().load_lag_s, lag_s, 0.05 * lag_s) << lag_s;
  }
}

TEST(MachineIdentifier, AnEntryCutShortTeachesNothing) {
  MachineIdentifier id;
  firmware::Config c;
  id.start(c);
  run_entry(id, c, 0.25, 28, 0.013, CycleState::hold);
  EXPECT_EQ(id.lags().load_fits, 0U);
  EXPECT_FLOAT_EQ(id.lags().load_lag_s, c.load_time_constant_s);
  run_entry(id, c, 0.25, 4, 0.013);  // too few rows
  EXPECT_EQ(id.lags().last_load, FitStatus::too_few_rows);
  EXPECT_FLOAT_EQ(id.lags().load_lag_s, c.load_time_constant_s);
}

TEST(MachineIdentifier, AveragesTheSawsLagOverItsEntries) {
  MachineIdentifier id;
  firmware::Config c;
  id.start(c);
  run_entry(id, c, 0.10, 28, 0.013);
  run_entry(id, c, 0.20, 28, 0.013);
  EXPECT_EQ(id.lags().load_fits, 2U);
  EXPECT_NEAR(id.lags().load_lag_s, 0.15, 0.006);
}

// The approach on a carriage of acceleration km per ampere against constant friction:
// the current accelerates it, holds the cruise and brakes it, as the move's PI would.
void run_approach(MachineIdentifier& id, const firmware::Config& c, double km) {
  constexpr double kFrictionRpmPerS = 25.0;
  double speed = 0.0;
  int tick = 0;
  for (int k = 0; k < 60; ++k) {
    TickWindow w = window(CycleState::approach, false);
    for (auto& s : w.samples) {
      const double current = tick < 120 ? 30.0 : (tick < 360 ? kFrictionRpmPerS / km : -15.0);
      speed = std::max(0.0, speed + (km * current - kFrictionRpmPerS) * kTickS);
      s.armature_current_a = static_cast<float>(current);
      s.speed_rpm = static_cast<float>(speed);
      ++tick;
    }
    id.observe(w, 0.0F, static_cast<float>(speed), c);
  }
  id.observe(window(CycleState::entry, false), 0.0F, 0.0F, c);
}

TEST(MachineIdentifier, FindsTheCarriagesAccelerationAndTheSpeedLoopsLag) {
  for (const double km : {30.0, 47.0, 70.0}) {
    MachineIdentifier id;
    firmware::Config c;
    id.start(c);
    run_approach(id, c, km);
    ASSERT_EQ(id.lags().last_speed, FitStatus::ok) << km;
    EXPECT_NEAR(id.lags().acceleration_rpm_per_s_per_a, km, 0.02 * km);
    const auto rise = control::closed_loop_rise_time<float>(
        {static_cast<float>(km), c.drive_small_lag_s},
        {c.speed_pi_gain_a_per_rpm, c.speed_pi_integral_time_s, true}, 0.005F);
    EXPECT_NEAR(id.lags().speed_lag_s, rise.time_s, 0.03F * rise.time_s) << km;
  }
}

TEST(MachineIdentifier, AnApproachWithoutExcitationKeepsTheNominalLag) {
  MachineIdentifier id;
  firmware::Config c;
  id.start(c);
  for (int k = 0; k < 60; ++k) {  // creeping at a constant speed and current
    TickWindow w = window(CycleState::approach, false);
    for (auto& s : w.samples) {
      s.armature_current_a = 0.5F;
      s.speed_rpm = 50.0F;
    }
    id.observe(w, 0.0F, 50.0F, c);
  }
  id.observe(window(CycleState::entry, false), 0.0F, 0.0F, c);
  EXPECT_NE(id.lags().last_speed, FitStatus::ok);
  EXPECT_EQ(id.lags().speed_fits, 0U);
  EXPECT_FLOAT_EQ(id.lags().speed_lag_s, c.speed_loop_time_constant_s);
}

}  // namespace

// The whole virtual sawmill: the saw's current along the log and its lag, the sensors
// against the geometry, the measurement signals, and repeatability.
#include "plant_sim/sawmill.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using plant_sim::Sawmill;
using plant_sim::Scenario;

Scenario uniform_log(double diameter_cm, double noise_a = 0.0, std::uint64_t seed = 1) {
  Scenario s;
  s.name = "uniform";
  s.log = {4.0, diameter_cm, diameter_cm, 1.0, {}, {}, 1.0, {}, {}, {}};
  s.saw = {17.9, 18.0, 0.001196, 0.15};
  s.sensors = {noise_a, seed};
  return s;
}

Scenario paper_log() {
  Scenario s = uniform_log(22.0, 0.2);
  s.log.exit_diameter_cm = 35.0;
  s.log.knots = {{1.2, 0.06, 1.8}};
  return s;
}

// The analog backup holds the carriage at a steady feed, forward.
void feed_on_backup(Sawmill& m, double speed_rpm) {
  m.console().backup_direction = 1;
  m.console().backup_speed_rpm = speed_rpm;
}

void run_until(Sawmill& m, const std::function<bool()>& done, double max_s = 60.0) {
  const auto max_steps = static_cast<std::uint64_t>(max_s / plant_sim::kStepS);
  for (std::uint64_t i = 0; i < max_steps && !done(); ++i) {
    m.step();
  }
}

// At a steady feed into a uniform log the cut's load is K_j n, and the saw draws the
// motor's steady current for it: the wheels' once-per-turn ripple, through their inertia,
// is all that is left on top.
TEST(Sawmill, SteadyCurrentIsTheMotorsForTheCutsLoad) {
  Sawmill m(uniform_log(35.0));
  feed_on_backup(m, 500.0);
  run_until(m, [&] { return m.truth().cut_position_m >= 1.5; });
  const auto& t = m.truth();
  ASSERT_TRUE(t.in_wood);
  EXPECT_NEAR(t.kj_a_per_rpm, 0.001196 * 35.0, 1e-12);
  EXPECT_NEAR(t.cut_load_a, t.kj_a_per_rpm * t.speed_rpm, 1e-9);
  EXPECT_NEAR(t.stator_current_a, m.saw().steady_current_a(t.cut_load_a),
              0.005 * t.stator_current_a);
  EXPECT_NEAR(t.no_load_current_a, 18.0, 1e-3);
  EXPECT_DOUBLE_EQ(t.load_current_a, t.stator_current_a - t.no_load_current_a);
}

TEST(Sawmill, TheCurrentTracksTheCutAlongATaperedLog) {
  Sawmill m(paper_log());
  feed_on_backup(m, 500.0);
  double worst = 0.0;
  run_until(m, [&] {
    const auto& t = m.truth();
    // Away from the entry and the knot, the lag behind a slowly growing K_j n and the
    // wheels' ripple are all that separate them.
    const bool steady = t.cut_position_m > 0.6 &&
                        (t.cut_position_m < 1.1 || t.cut_position_m > 1.8) &&
                        t.cut_position_m < 3.9;
    if (steady) {
      const double expected = m.saw().steady_current_a(t.cut_load_a);
      worst = std::max(worst, std::abs(t.stator_current_a / expected - 1.0));
    }
    return t.cut_position_m > 3.9;
  });
  EXPECT_LT(worst, 0.02);
}

// The lag comes out of the mechanics: the wheels' inertia over the slope of the motor's
// torque-speed curve (saw_motor_test.cpp holds the motor alone to 5 %). Fed by the analog
// backup, a small step in hardness at the rating (a 30 cm log at 500 rpm draws it) answers
// with the scenario's T_j to 10 %: the added cutting force slows the carriage a little,
// and the backup's PI takes its 70 ms to win the speed back.
TEST(Sawmill, ASmallStepAtTheRatingHasTimeConstantTj) {
  Scenario s = uniform_log(17.9 / (0.001196 * 500.0));
  s.saw.ripple_fraction = 0.0;
  s.log.hardness_profile = {{1.999, 1.0}, {2.001, 1.05}};
  Sawmill m(s);
  feed_on_backup(m, 500.0);
  run_until(m, [&] { return m.truth().cut_position_m >= 2.0; });
  const double before_a = m.truth().stator_current_a;
  const double t0 = m.truth().time_s;
  std::vector<std::pair<double, double>> samples;
  run_until(m, [&] {
    samples.emplace_back(m.truth().time_s - t0, m.truth().stator_current_a);
    return m.truth().time_s - t0 > 1.5;
  });
  const double final_a = samples.back().second;
  double t63 = -1.0;
  for (const auto& [t, i] : samples) {
    if (i - before_a >= (final_a - before_a) * (1.0 - std::exp(-1.0))) {
      t63 = t;
      break;
    }
  }
  EXPECT_NEAR(t63, 0.15, 0.10 * 0.15);
}

TEST(Sawmill, SensorsFollowTheGeometry) {
  Sawmill m(paper_log());
  const auto& g = m.config().geometry;
  EXPECT_TRUE(m.sensors().position.at_loading);
  EXPECT_FALSE(m.sensors().position.at_entry);
  feed_on_backup(m, 300.0);
  bool saw_entry = false;
  bool face_before_wood = false;
  double tail_first_x = -1.0;
  run_until(m, [&] {
    const auto s = m.sensors().position;
    const double p = m.truth().position_m;
    const double x = m.truth().cut_position_m;
    if (s.at_entry) {
      saw_entry = true;
      EXPECT_NEAR(p, g.entry_position_m(), g.position_sensor_band_m + 1e-3);
    }
    if (s.log_face_at_blade && x < 0.0) {
      face_before_wood = true;  // the photocell sees the face just before the blade
    }
    if (s.tail_at_blade && tail_first_x < 0.0) {
      tail_first_x = x;
    }
    EXPECT_FALSE(s.at_loading && p > 0.1);
    return x > 4.2;
  });
  EXPECT_TRUE(saw_entry);
  EXPECT_TRUE(face_before_wood);
  EXPECT_NEAR(tail_first_x, 4.0 - g.tail_warning_m, 2e-3);
  EXPECT_FALSE(m.sensors().position.tail_at_blade);  // the log has left the blade
  EXPECT_FALSE(m.sensors().position.log_face_at_blade);
  EXPECT_EQ(m.truth().load_current_a < 5.0, true);  // decaying once out of the wood
}

TEST(Sawmill, LogPlacementOnTheCarriageShiftsWhereTheCutBegins) {
  plant_sim::PlantConfig config;
  config.geometry.log_face_offset_m = -0.5;  // face laid half a metre behind the face line
  Sawmill m(uniform_log(30.0), config);
  feed_on_backup(m, 300.0);
  run_until(m, [&] { return m.truth().in_wood; });
  EXPECT_NEAR(m.truth().position_m, config.geometry.blade_position_m + 0.5, 1e-3);
  EXPECT_NEAR(m.truth().cut_position_m, 0.0, 1e-3);
}

TEST(Sawmill, AnIdealTransducerReadsTheIdleCurrentPlusTheScenariosNoise) {
  Scenario s = uniform_log(30.0, 0.2, 7);
  s.sensors.current_transducer = plant_sim::CurrentTransducer::ideal;
  Sawmill m(s);
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    m.step();
    const double v = m.measured(plant_sim::AnalogSignal::saw_current);
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / kSamples;
  const double stddev = std::sqrt(sum_sq / kSamples - mean * mean);
  EXPECT_NEAR(mean, 18.0, 0.01);  // idle: I0 only
  EXPECT_NEAR(stddev, 0.2, 0.2 * 0.03);
}

TEST(Sawmill, TachometerCarriesCommutatorRipple) {
  Sawmill m(uniform_log(30.0));
  feed_on_backup(m, 600.0);
  run_until(m, [&] { return m.truth().time_s > 1.5; });
  double low = 1e9;
  double high = -1e9;
  for (int i = 0; i < 2000; ++i) {
    m.step();
    const double ratio = m.measured(plant_sim::AnalogSignal::tachometer) / m.truth().speed_rpm;
    low = std::min(low, ratio);
    high = std::max(high, ratio);
  }
  // 1 % ripple at 16 cycles per turn (160 Hz at 600 rpm) through the 1 ms filter.
  EXPECT_GT(high - low, 0.005);
  EXPECT_LT(high - low, 0.025);
  EXPECT_NEAR((high + low) / 2.0, 1.0, 0.005);
}

TEST(Sawmill, HandoverFromComputerToBackupIsBumplessAtThePlant) {
  Sawmill m(uniform_log(30.0));
  plant_sim::ComputerCommands c;
  c.computer_selected = true;
  c.drive_forward = true;
  c.current_reference_a = 30.0;
  m.command(c);
  m.console().backup_direction = 1;
  m.console().backup_speed_rpm = 0.0;  // the operator's pot is still at zero
  run_until(m, [&] { return m.truth().speed_rpm > 300.0; });
  const double before = m.drive().state().armature_current_a;
  c.computer_selected = false;
  m.command(c);
  m.step();
  // The analog regulator tracked the computer's reference: no step at the switch.
  EXPECT_NEAR(m.drive().state().armature_current_a, before, 0.5);
}

TEST(Sawmill, SameSeedSameRunOtherSeedOtherNoise) {
  const auto trace = [](std::uint64_t seed) {
    Sawmill m(uniform_log(30.0, 0.2, seed));
    feed_on_backup(m, 500.0);
    std::vector<double> out;
    for (int i = 0; i < 50000; ++i) {
      m.step();
      if (i % 50 == 0) {
        out.push_back(m.measured(plant_sim::AnalogSignal::saw_current));
        out.push_back(m.truth().position_m);
      }
    }
    return out;
  };
  const auto a = trace(1);
  EXPECT_EQ(a, trace(1));
  const auto b = trace(2);
  EXPECT_NE(a, b);
  // Only the noise differs: the mechanics (every second entry) are identical.
  for (std::size_t i = 1; i < a.size(); i += 2) {
    ASSERT_EQ(a[i], b[i]);
  }
}

}  // namespace

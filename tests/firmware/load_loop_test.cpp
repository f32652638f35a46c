// The 40 ms context's parts alone (firmware/load_loop.hpp): the entry guard and the cut's
// feed (FeedControl), and the board statistics (BoardTracker). Numbers in, numbers out.
#include "firmware/load_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "firmware/derived_config.hpp"

namespace {

using firmware::BoardRecord;
using firmware::BoardTracker;
using firmware::Config;
using firmware::CycleState;
using firmware::FeedControl;
using firmware::LoadSample;
using firmware::TickWindow;

const Config kConfig{};

control::SelfTuner<float> tuner() {
  control::SelfTuner<float> t;
  EXPECT_EQ(t.configure(firmware::tuner_config(kConfig)), control::TunerError::none);
  return t;
}

// The setpoint as LoadLoop hands it over, in the load measure: at the rated current the
// measure reads the operator's setpoint itself.
const float kSetpoint = kConfig.current_setpoint_a;
const float kLagS = kConfig.load_time_constant_s;

TickWindow window(CycleState state, float reference_rpm, bool cutting = true) {
  TickWindow w{};
  w.state = state;
  w.speed_reference_rpm = reference_rpm;
  w.cutting = cutting;
  return w;
}

TEST(FeedControl, OutsideTheCutTheFeedIsTheCarriagesReference) {
  FeedControl f;
  auto t = tuner();
  f.step(window(CycleState::approach, 300.0F, false),
         {CycleState::approach, CycleState::idle, 0.0F, 300.0F, kSetpoint, kLagS, false, 300.0F},
         kConfig, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), 300.0F);
}

TEST(FeedControl, TheEntryGuardHoldsTheEntryFeedUnlessItOverloads) {
  FeedControl f;
  auto t = tuner();
  const float entry = firmware::entry_rpm(kConfig);
  f.step(window(CycleState::entry, entry),
         {CycleState::entry, CycleState::approach, 5.0F, entry, kSetpoint, kLagS, false, entry},
         kConfig, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), entry);
  const float creep = firmware::rpm_from_m_min(kConfig.creep_feed_m_min, kConfig.feed_per_rpm_m_s);
  const LoadSample hard{CycleState::entry,
                        CycleState::entry,
                        1.5F * kConfig.current_setpoint_a,
                        entry,
                        kSetpoint,
                        kLagS,
                        false,
                        entry};
  // 1.5 times the setpoint at the face, and rising: in proportion to the load it settles
  // to, I + T_j dI/dt = 26.9 + 3.75 x 21.9 A, which is under the creep feed.
  f.step(window(CycleState::entry, entry), hard, kConfig, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), creep);
  // Settled there: in proportion to the load, before any estimate.
  f.step(window(CycleState::entry, entry), hard, kConfig, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), entry / 1.5F);
  // Never below the creep feed.
  f.step(window(CycleState::entry, entry),
         {CycleState::entry, CycleState::entry, 100.0F * kConfig.current_setpoint_a, entry,
          kSetpoint, kLagS, false, entry},
         kConfig, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), creep);
}

TEST(FeedControl, TheCutStartsBumplesslyFromTheCarriagesFeed) {
  FeedControl f;
  auto t = tuner();
  const float entry = firmware::entry_rpm(kConfig);
  for (int i = 0; i < 12; ++i) {
    f.step(window(CycleState::entry, entry),
           {CycleState::entry, i == 0 ? CycleState::approach : CycleState::entry, 4.0F, entry,
            kSetpoint, kLagS, false, entry},
           kConfig, t);
  }
  // At the setpoint exactly, the first step of the PID keeps the feed it took over.
  f.step(window(CycleState::cut, entry),
         {CycleState::cut, CycleState::entry, kConfig.current_setpoint_a, entry, kSetpoint, kLagS,
          false, entry},
         kConfig, t);
  EXPECT_NEAR(f.feed_rpm(), entry, 1e-3F);
  // Under the setpoint the feed rises, at most at its rise rate.
  f.step(window(CycleState::cut, entry),
         {CycleState::cut, CycleState::cut, 5.0F, entry, kSetpoint, kLagS, false, entry}, kConfig,
         t);
  EXPECT_GT(f.feed_rpm(), entry);
  EXPECT_LE(f.feed_rpm() - entry, firmware::feed_limits(kConfig).max_rise + 1e-3F);
}

// The gullet limit bounds the cut's feed where the window knows the pass's height: a
// light load (the PID wants more) rises to the bound, approaches it by a shrinking share
// of the gap, and never passes it; without the plane there is no bound.
float gullet_bound_rpm(const Config& c, float height_cm) {
  const control::Blade<float> b{c.blade_pitch_mm, c.gullet_area_mm2, c.blade_speed_m_s,
                                c.gullet_fill};
  return 0.98F * firmware::rpm_from_m_min(control::gullet_feed_m_s(b, height_cm) * 60.0F,
                                          c.feed_per_rpm_m_s);
}

TEST(FeedControl, TheGulletLimitBoundsTheCutsFeed) {
  FeedControl f;
  auto t = tuner();
  TickWindow w = window(CycleState::cut, 200.0F);
  w.cut_position_m = 1.0F;
  w.pass.log = {3.0F, 26.0F, 26.0F, 0.0F, 0.0F};  // a cylinder: 26 cm through the pith
  w.pass.offset_known = true;
  // On the largest log within the scanner's accuracy: 26.5 cm, 47.4 m/min, 806 rpm.
  const float bound = gullet_bound_rpm(kConfig, 26.0F + kConfig.scan_tolerance_cm);
  float rpm = 200.0F;
  float last_step = 1e9F;
  for (int i = 0; i < 100; ++i) {
    w.speed_reference_rpm = rpm;
    f.step(w,
           {CycleState::cut, i == 0 ? CycleState::entry : CycleState::cut, 5.0F, rpm, kSetpoint,
            kLagS, false, rpm},
           kConfig, t);
    EXPECT_LE(f.feed_rpm(), bound * 1.0001F) << i;
    if (rpm > 0.8F * bound) {
      EXPECT_LE(f.feed_rpm() - rpm, last_step + 1e-3F) << i;  // the rise shrinks near it
      last_step = f.feed_rpm() - rpm;
    }
    rpm = f.feed_rpm();
  }
  EXPECT_NEAR(rpm, bound, 0.01F * bound);
  EXPECT_NEAR(f.gullet_limit_rpm(), bound, 1e-3F * bound);
  // The plane unknown: the feed limit alone.
  w.pass.offset_known = false;
  for (int i = 0; i < 100; ++i) {
    w.speed_reference_rpm = rpm;
    f.step(w, {CycleState::cut, CycleState::cut, 5.0F, rpm, kSetpoint, kLagS, false, rpm}, kConfig,
           t);
    rpm = f.feed_rpm();
  }
  EXPECT_EQ(f.gullet_limit_rpm(), 0.0F);
  EXPECT_NEAR(rpm, firmware::feed_limits(kConfig).maximum, 1e-3F);
}

TEST(FeedControl, TheGulletBoundLooksAheadOfTheBlade) {
  FeedControl f;
  auto t = tuner();
  TickWindow w = window(CycleState::cut, 300.0F);
  w.pass.log = {2.0F, 20.0F, 40.0F, 0.0F, 0.0F};  // 1 cm of diameter every 10 cm
  w.pass.offset_known = true;
  w.cut_position_m = 1.0F;
  f.step(w, {CycleState::cut, CycleState::entry, 5.0F, 300.0F, kSetpoint, kLagS, false, 300.0F},
         kConfig, t);
  // Two windows at 80 m/min ahead, 0.107 m: the diameter there is 31.07 cm, and the
  // scanner's accuracy over it.
  const float ahead_m = kConfig.max_cut_feed_m_min / 60.0F * 0.08F;
  EXPECT_NEAR(f.gullet_limit_rpm(),
              gullet_bound_rpm(kConfig, 30.0F + 10.0F * ahead_m + kConfig.scan_tolerance_cm),
              1e-3F * f.gullet_limit_rpm());
}

// The scanner's accuracy is the operator's: an exact scanner (0) bounds the feed on the
// scan itself, a coarser one on a log that much larger, slower by the height's ratio.
TEST(FeedControl, TheGulletBoundAllowsForTheScannersAccuracy) {
  const auto bound_at = [](float tolerance_cm) {
    FeedControl f;
    auto t = tuner();
    Config c = kConfig;
    c.scan_tolerance_cm = tolerance_cm;
    TickWindow w = window(CycleState::cut, 300.0F);
    w.pass.log = {3.0F, 26.0F, 26.0F, 0.0F, 0.0F};
    w.pass.offset_known = true;
    w.pass.offset_cm = 5.0F;
    w.cut_position_m = 1.0F;
    f.step(w, {CycleState::cut, CycleState::entry, 5.0F, 300.0F, kSetpoint, kLagS, false, 300.0F},
           c, t);
    return f.gullet_limit_rpm();
  };
  // 5 cm off the pith: chords of 24.0 cm on the scan and 25.1 cm on the log 1 cm larger.
  EXPECT_NEAR(bound_at(0.0F), gullet_bound_rpm(kConfig, control::chord_cm(26.0F, 5.0F)),
              1e-3F * bound_at(0.0F));
  EXPECT_NEAR(bound_at(1.0F), gullet_bound_rpm(kConfig, control::chord_cm(27.0F, 5.0F)),
              1e-3F * bound_at(1.0F));
  EXPECT_LT(bound_at(1.0F), bound_at(0.0F));
}

// The cut's first rise, on a measure that shows the load three windows late: through a
// slow transducer the PID does not take the feed past setpoint / K_j (the estimate of
// that window) before the load is in the setpoint band; on a measure without that lag it
// is not held, and here, where the load lags after all, it does go past. Returns by how
// much at most, as a share of that feed.
float first_rise_excess(bool lagging_measure) {
  FeedControl f;
  auto t = tuner();
  const float entry = firmware::entry_rpm(kConfig);
  const float kj = 4.0F / entry;
  for (int i = 0; i < 12; ++i) {
    f.step(window(CycleState::entry, entry),
           {CycleState::entry, i == 0 ? CycleState::approach : CycleState::entry, 4.0F, entry,
            kSetpoint, kLagS, lagging_measure, entry},
           kConfig, t);
  }
  float fed[3] = {entry, entry, entry};
  float excess = -1.0F;
  bool in_band = false;
  for (int i = 0; i < 60 && !in_band; ++i) {
    const float load = kj * fed[i % 3];  // the feed of three windows ago
    in_band = load > (1.0F - kConfig.backoff_margin) * kSetpoint;
    f.step(window(CycleState::cut, fed[(i + 2) % 3]),
           {CycleState::cut, i == 0 ? CycleState::entry : CycleState::cut, load, fed[(i + 2) % 3],
            kSetpoint, kLagS, lagging_measure, fed[(i + 2) % 3]},
           kConfig, t);
    fed[i % 3] = f.feed_rpm();
    const float allowed = kSetpoint / f.estimator().kj_a_per_rpm();
    excess = in_band ? excess : std::max(excess, f.feed_rpm() / allowed - 1.0F);
  }
  return excess;
}

TEST(FeedControl, TheCutsFirstRiseWaitsForASlowTransducer) {
  EXPECT_LE(first_rise_excess(true), 1e-4F);
  EXPECT_GT(first_rise_excess(false), 0.05F);
}

TEST(FeedControl, AMonitoredCutHoldsTheMonitorFeed) {
  Config c = kConfig;
  c.monitor_only = true;
  FeedControl f;
  auto t = tuner();
  f.step(window(CycleState::cut, 100.0F),
         {CycleState::cut, CycleState::entry, 2.0F, 100.0F, kSetpoint, kLagS, false, 100.0F}, c, t);
  EXPECT_FLOAT_EQ(f.feed_rpm(), firmware::rpm_from_m_min(c.monitor_feed_m_min, c.feed_per_rpm_m_s));
}

TEST(BoardTracker, SendsOneRecordPerBoardWithItsMeans) {
  BoardTracker b;
  BoardRecord r{};
  const float k1 = kConfig.feed_per_rpm_m_s;
  const float feeds_rpm[] = {200.0F, 400.0F};
  const float currents_a[] = {10.0F, 20.0F};
  for (int i = 0; i < 2; ++i) {
    TickWindow w = window(CycleState::cut, feeds_rpm[i]);
    ASSERT_FALSE(b.track(
        w, {CycleState::cut, CycleState::cut, currents_a[i], 0.0F, kSetpoint, kLagS, false, 0.0F},
        kConfig, 0.01F * static_cast<float>(i + 1), r));
  }
  TickWindow end = window(CycleState::tail_stop, 0.0F, false);
  end.boards = 3;
  end.last_board_length_m = 2.5F;
  ASSERT_TRUE(b.track(
      end, {CycleState::tail_stop, CycleState::cut, 0.0F, 0.0F, kSetpoint, kLagS, false, 0.0F},
      kConfig, 0.0F, r));
  EXPECT_EQ(r.number, 3U);
  EXPECT_FLOAT_EQ(r.length_m, 2.5F);
  EXPECT_FLOAT_EQ(r.cut_time_s, 0.08F) << "two 40 ms windows";
  EXPECT_FLOAT_EQ(r.mean_feed_m_min, firmware::m_min_from_rpm(300.0F, k1));
  EXPECT_FLOAT_EQ(r.min_feed_m_min, firmware::m_min_from_rpm(200.0F, k1));
  EXPECT_FLOAT_EQ(r.peak_current_a, 20.0F);
  EXPECT_FLOAT_EQ(r.mean_current_a, 15.0F);
  EXPECT_FLOAT_EQ(r.max_kj_a_per_rpm, 0.02F);
  EXPECT_FALSE(b.track(
      end,
      {CycleState::tail_stop, CycleState::tail_stop, 0.0F, 0.0F, kSetpoint, kLagS, false, 0.0F},
      kConfig, 0.0F, r))
      << "once";
}

TEST(BoardTracker, AnInterruptedCutSendsNothing) {
  BoardTracker b;
  BoardRecord r{};
  b.track(window(CycleState::cut, 300.0F),
          {CycleState::cut, CycleState::cut, 10.0F, 0.0F, kSetpoint, kLagS, false, 0.0F}, kConfig,
          0.01F, r);
  EXPECT_FALSE(
      b.track(window(CycleState::stopping, 0.0F, false),
              {CycleState::stopping, CycleState::cut, 0.0F, 0.0F, kSetpoint, kLagS, false, 0.0F},
              kConfig, 0.0F, r));
  EXPECT_FALSE(
      b.track(window(CycleState::tail_stop, 0.0F, false),
              {CycleState::tail_stop, CycleState::cut, 0.0F, 0.0F, kSetpoint, kLagS, false, 0.0F},
              kConfig, 0.0F, r))
      << "the windows of the stopped cut are forgotten";
}

// An unscanned log's opening cut: the face is past, so the window says the blade is in
// the wood, but the saw shows none. The entry's batch waits for the load and settles on
// it, rather than taking K_j from the air or from the load's first rise.
TEST(FeedControl, TheEntrysBatchWaitsForTheWoodsLoad) {
  FeedControl f;
  auto t = tuner();
  const float entry = firmware::entry_rpm(kConfig);
  const auto tracking = [&] {
    return f.estimator().health().phase == identification::EstimatorPhase::tracking;
  };
  for (int i = 0; i < 40; ++i) {
    f.step(window(CycleState::entry, entry),
           {CycleState::entry, i == 0 ? CycleState::approach : CycleState::entry, 0.1F, entry,
            kSetpoint, kLagS, false, entry},
           kConfig, t);
  }
  EXPECT_FALSE(tracking()) << "1.6 s of air is no batch";
  for (int i = 0; i < 40; ++i) {
    f.step(window(CycleState::entry, entry),
           {CycleState::entry, CycleState::entry, 4.0F, entry, kSetpoint, kLagS, false, entry},
           kConfig, t);
  }
  ASSERT_TRUE(tracking());
  EXPECT_NEAR(f.estimator().kj_a_per_rpm(), 4.0F / entry, 0.02F * 4.0F / entry);
}

// An opening cut's sliver: its chord grows from nothing, so the saw shows a fraction of
// an ampere at the entry feed well before the chord is tall. 2.5 % of the setpoint
// (0.45 A, over six times the 40 ms mean's noise) is wood; the air's 0.1 A is not.
TEST(FeedControl, ASliverOfWoodIsWoodToTheEntrysBatch) {
  FeedControl f;
  auto t = tuner();
  const float entry = firmware::entry_rpm(kConfig);
  for (int i = 0; i < 40; ++i) {
    f.step(window(CycleState::entry, entry),
           {CycleState::entry, i == 0 ? CycleState::approach : CycleState::entry, 0.6F, entry,
            kSetpoint, kLagS, false, entry},
           kConfig, t);
  }
  ASSERT_EQ(f.estimator().health().phase, identification::EstimatorPhase::tracking);
  EXPECT_NEAR(f.estimator().kj_a_per_rpm(), 0.6F / entry, 0.02F * 0.6F / entry);
}

}  // namespace

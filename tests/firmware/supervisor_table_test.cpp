// The 5 ms checks as data (firmware/supervisor.hpp), unit by unit: for every row of
// kFastChecks, a sample that makes its condition true latches its fault after exactly
// its debounce policy's ticks and not one tick before, a persisting cause survives a
// reset while it holds, and a healthy sample latches nothing. Then the 40 ms checks and
// deadlines. No plant: the supervisor takes numbers.
#include "firmware/supervisor.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "firmware/derived_config.hpp"

namespace {

using firmware::CheckContext;
using firmware::CycleState;
using firmware::Direction;
using firmware::FastInputs;
using firmware::FastSupervisor;
using firmware::Fault;
using firmware::Hold;

const firmware::Config kConfig{};
const firmware::FastLimits kLimits = firmware::fast_limits(kConfig);

// A healthy sample: a carriage in the cut, up to 300 rpm from standstill at 50 rpm a
// tick, the saw loaded, every input as it should be. The tachometer's counts follow the
// speed (0.977 rpm a count from mid-scale), with a count of ripple.
FastInputs healthy(std::uint32_t tick) {
  FastInputs in;
  in.now_us = 5000 * static_cast<std::int64_t>(tick + 1);
  in.adc_ok = true;
  in.saw_current_a = 30.0F;
  in.saw_counts = static_cast<hal::Counts>(1536 + tick % 7);  // noise moves it every tick
  const std::uint32_t ramp_rpm = tick < 6U ? 50U * tick : 300U;
  in.speed_rpm = static_cast<float>(ramp_rpm + tick % 3);
  in.tach_counts = static_cast<hal::Counts>(2048 + (ramp_rpm * 1024U) / 1000U + tick % 3);
  in.armature_current_a = 10.0F;
  in.armature_counts = 2253;
  in.drive_ready = true;
  return in;
}
CheckContext healthy_context(std::uint32_t tick) {
  return {.state = CycleState::cut,
          .engaged = Direction::forward,
          .reference_rpm = 300.0F,
          .store_writes = 0,
          .load_sequence = tick / 8U + 1U};  // the 40 ms loop answers every 8 ticks
}

// What makes each check's condition true, on top of a healthy sample: applied to the
// sample the checks see (after the tachometer screen), or to the raw reading; and the
// ticks the condition itself takes to build up (a charge, a count of silent ticks, a
// sample to compare with) before its hold begins.
// Each also states, independently of the table, the fault it must latch and the ticks of
// its hold at the default configuration (docs/firmware.md).
struct Provocation {
  std::function<void(FastInputs&, CheckContext&, std::uint32_t tick)> apply;
  Fault fault;
  std::uint32_t hold_ticks;
  std::uint32_t build_up = 0;
  bool on_the_raw_reading = false;
};
constexpr std::uint32_t kSettledTicks = 16;

const std::map<std::string, Provocation> kProvocations = {
    {"emergency_stop",
     {[](auto& in, auto&, auto) { in.emergency_stop = true; }, Fault::emergency_stop, 1}},
    {"drive_not_ready",
     {[](auto& in, auto&, auto) { in.drive_ready = false; }, Fault::drive_not_ready, 2}},
    {"travel_limit",
     {[](auto& in, auto&, auto) { in.forward_limit = true; }, Fault::travel_limit, 1}},
    // Two samples of stator current over the jam level, 108 A.
    {"saw_jam", {[](auto& in, auto&, auto) { in.saw_current_a = 110.0F; }, Fault::saw_jam, 2}},
    {"saw_current_rail",
     {[](auto& in, auto&, auto) { in.saw_counts = 4095; }, Fault::saw_current_sensor, 3}},
    {"saw_current_low",
     {[](auto& in, auto&, auto) { in.saw_current_a = 8.0F; }, Fault::saw_current_sensor, 40}},
    // 2 s frozen in the cut, counted from the first repeat.
    {"saw_current_stuck",
     {[](auto& in, auto&, auto) { in.saw_counts = 1500; }, Fault::saw_current_sensor, 400, 1}},
    {"converter_failed",
     {[](auto& in, auto&, auto) { in.adc_ok = false; }, Fault::saw_current_sensor, 1}},
    {"armature_current_rail",
     {[](auto& in, auto&, auto) { in.armature_counts = 0; }, Fault::armature_current_sensor, 3}},
    {"tachometer_rail",
     {[](auto& in, auto&, auto) { in.tach_counts = 4095; }, Fault::tachometer, 3}},
    // Not one count while the drive pushes 80 A: (80 - 10) A x 5 ms a tick passes the
    // 1.5 A s on the fifth.
    {"tachometer_frozen",
     {[](auto& in, auto&, auto) {
        in.tach_counts = healthy(kSettledTicks - 1).tach_counts;
        in.armature_current_a = 80.0F;
      },
      Fault::tachometer, 1, 4}},
    // 0.3 s of 45 A and no speed.
    {"tachometer_lost",
     {[](auto& in, auto&, auto) {
        in.speed_rpm = 0.0F;
        in.armature_current_a = 45.0F;
      },
      Fault::tachometer, 60}},
    // Frozen through the entry at the entry feed (1.5 ripple cycles at 0.8 of 136 rpm are
    // 52 ms: 10 ticks), counted from the first repeat.
    {"tachometer_still",
     {[](auto& in, auto& ctx, auto) {
        in.tach_counts = 2100;
        ctx.state = CycleState::entry;
        ctx.reference_rpm = kLimits.entry_rpm;
      },
      Fault::tachometer, 10, 1}},
    // 0.1 s against the engaged direction.
    {"tachometer_backwards",
     {[](auto& in, auto&, auto) { in.speed_rpm = -25.0F; }, Fault::tachometer, 20}},
    // The screen holds two leaps and takes the third.
    {"tachometer_leaping",
     {[](auto& in, auto&, auto) { in.speed_rpm = 900.0F; }, Fault::tachometer, 1, 2, true}},
    // Every tick 8 ms after the last.
    {"tick_late",
     {[](auto& in, auto&, std::uint32_t tick) {
        in.now_us += 3000 * static_cast<std::int64_t>(tick + 1 - kSettledTicks);
      },
      Fault::loop_overrun, 1}},
    // No new answer: stale from the second tick, over two windows on the eighteenth.
    {"load_loop_silent",
     {[](auto&, auto& ctx, auto) { ctx.load_sequence = 1; }, Fault::loop_overrun, 1, 17}},
};
const std::map<std::string, Provocation>& provocations() {
  return kProvocations;
}

// Ticks of a healthy sample with the check's provocation on top, until `fault` latches;
// 0 if it never does within `limit`.
std::uint32_t ticks_until(FastSupervisor& s, const std::string& check, Fault fault,
                          std::uint32_t limit) {
  const Provocation& provoke = provocations().at(check);
  for (std::uint32_t n = 0; n < limit; ++n) {
    const std::uint32_t tick = kSettledTicks + n;
    FastInputs in = healthy(tick);
    CheckContext ctx = healthy_context(tick);
    if (provoke.on_the_raw_reading) {
      provoke.apply(in, ctx, tick);
      s.screen_tachometer(in);
    } else {
      s.screen_tachometer(in);
      provoke.apply(in, ctx, tick);
    }
    s.check(in, ctx, kConfig, kLimits);
    if (s.faults().is_latched(fault)) {
      return n + 1;
    }
  }
  return 0;
}

// A supervisor that has seen kSettledTicks healthy ticks (the comparisons with the last
// sample and the deadlines have a history then).
FastSupervisor settled() {
  FastSupervisor s;
  for (std::uint32_t tick = 0; tick < kSettledTicks; ++tick) {
    FastInputs in = healthy(tick);
    s.screen_tachometer(in);
    s.check(in, healthy_context(tick), kConfig, kLimits);
  }
  return s;
}

class FastCheckRow : public testing::TestWithParam<firmware::FastCheck> {};

TEST_P(FastCheckRow, LatchesItsFaultAfterItsHold) {
  const firmware::FastCheck& check = GetParam();
  ASSERT_EQ(provocations().count(check.name), 1U) << check.name << " has no provocation";
  FastSupervisor s = settled();
  ASSERT_EQ(s.faults().latched(), 0U) << "healthy ticks latch nothing";
  const Provocation& p = provocations().at(check.name);
  EXPECT_EQ(check.fault, p.fault) << check.name;
  EXPECT_EQ(kLimits.ticks(check.hold), p.hold_ticks) << check.name;
  const std::uint32_t due = p.build_up + p.hold_ticks;
  EXPECT_EQ(ticks_until(s, check.name, p.fault, due + 50U), due) << check.name;
}

TEST_P(FastCheckRow, APersistingCauseSurvivesAReset) {
  const firmware::FastCheck& check = GetParam();
  FastSupervisor s = settled();
  ASSERT_NE(ticks_until(s, check.name, check.fault, 2000), 0U) << check.name;
  const std::uint32_t remaining = s.faults().reset();
  // The safety inputs, the jam and the converters at a rail are judged at rest too.
  static const std::set<std::string> kPersisting = {
      "emergency_stop",   "drive_not_ready",  "travel_limit",    "saw_jam",
      "saw_current_rail", "converter_failed", "tachometer_rail", "armature_current_rail"};
  const bool persists = kPersisting.count(check.name) == 1U;
  EXPECT_EQ(check.cause_persists, persists) << check.name;
  EXPECT_EQ((remaining & firmware::bit(check.fault)) != 0U, persists) << check.name;
}

INSTANTIATE_TEST_SUITE_P(Table, FastCheckRow, testing::ValuesIn(firmware::kFastChecks),
                         [](const testing::TestParamInfo<firmware::FastCheck>& row) {
                           return std::string(row.param.name);
                         });

TEST(FastChecks, EveryRowHasANameOnceAndAFaultOfTheFastMask) {
  std::map<std::string, int> names;
  for (const auto& c : firmware::kFastChecks) {
    ++names[c.name];
    EXPECT_NE(firmware::kFastCheckFaults & firmware::bit(c.fault), 0U) << c.name;
  }
  for (const auto& [name, count] : names) {
    EXPECT_EQ(count, 1) << name;
  }
  EXPECT_EQ(names.size(), firmware::kFastCheckCount);
}

TEST(FastSupervisor, AHealthyCutLatchesNothingOverAMinute) {
  FastSupervisor s;
  for (std::uint32_t tick = 0; tick < 12000; ++tick) {
    FastInputs in = healthy(tick);
    s.screen_tachometer(in);
    s.check(in, healthy_context(tick), kConfig, kLimits);
  }
  EXPECT_EQ(s.faults().latched(), 0U);
  EXPECT_EQ(s.overruns(), 0U);
}

TEST(FastSupervisor, TheScreenHoldsALeapAndTakesAThirdAsTheNewLevel) {
  FastSupervisor s = settled();
  FastInputs in = healthy(kSettledTicks);
  in.speed_rpm = 900.0F;
  s.screen_tachometer(in);
  EXPECT_FLOAT_EQ(in.speed_rpm, healthy(kSettledTicks - 1).speed_rpm) << "the last good sample";
  in.speed_rpm = 900.0F;
  s.screen_tachometer(in);
  in.speed_rpm = 900.0F;
  s.screen_tachometer(in);
  EXPECT_FLOAT_EQ(in.speed_rpm, 900.0F);
  s.check(in, healthy_context(kSettledTicks), kConfig, kLimits);
  EXPECT_TRUE(s.faults().is_latched(Fault::tachometer));
}

TEST(FastSupervisor, AParameterSaveExcusesOneLateTick) {
  FastSupervisor s = settled();
  FastInputs in = healthy(kSettledTicks);
  in.now_us += 400000;  // the CPU stood still through a flash erase
  CheckContext ctx = healthy_context(kSettledTicks);
  ctx.store_writes = 2;  // a save began and ended since the last tick
  s.check(in, ctx, kConfig, kLimits);
  EXPECT_FALSE(s.faults().is_latched(Fault::loop_overrun));
  EXPECT_EQ(s.overruns(), 0U);
}

TEST(FastSupervisor, TheLoadLoopsCausesAreTakenOncePerAnswer) {
  FastSupervisor s;
  firmware::LoadOutput load{};
  load.slow_causes = firmware::bit(Fault::loop_overrun) | firmware::bit(Fault::link_timeout);
  load.window = 7;
  s.take_slow_causes(load);
  s.take_slow_causes(load);
  EXPECT_EQ(s.overruns(), 1U) << "the same answer twice is one overrun";
  EXPECT_TRUE(s.faults().is_latched(Fault::link_timeout));
  load.slow_causes = 0;
  load.window = 8;
  s.take_slow_causes(load);
  EXPECT_EQ(s.faults().reset() & firmware::bit(Fault::link_timeout), 0U)
      << "the 40 ms loop judged the link's cause gone";
}

// The 40 ms checks.
firmware::SlowCheckInputs identifying() {
  return {.state = CycleState::cut, .tuner_configured = true};
}

TEST(SlowChecks, ReportWhatIdentificationTuningAndTheLinkShow) {
  const auto causes = [](const firmware::SlowCheckInputs& in) {
    return firmware::slow_causes(in, kConfig);
  };
  EXPECT_EQ(causes(identifying()), 0U);
  auto in = identifying();
  in.consecutive_rejected = kConfig.estimator_reject_limit;
  EXPECT_EQ(causes(in), firmware::bit(Fault::estimator_unhealthy));
  in.consecutive_rejected = kConfig.estimator_reject_limit - 1U;
  EXPECT_EQ(causes(in), 0U);
  in = identifying();
  in.estimate_invalid = true;
  EXPECT_EQ(causes(in), firmware::bit(Fault::estimator_unhealthy));
  in.state = CycleState::return_to_entry;
  EXPECT_EQ(causes(in), 0U) << "only while identifying";
  in = identifying();
  in.remote_control = true;
  in.link_silent_ms = 2001;
  EXPECT_EQ(causes(in), firmware::bit(Fault::link_timeout));
  in.link_silent_ms = 2000;
  EXPECT_EQ(causes(in), 0U);
  in.link_silent_ms = 5000;
  in.state = CycleState::idle;
  EXPECT_EQ(causes(in), 0U) << "the link matters only while the carriage is active";
  in = identifying();
  in.tuner_configured = false;
  EXPECT_EQ(causes(in), firmware::bit(Fault::estimator_unhealthy)) << "no tuner in the cut";
  in.state = CycleState::return_to_entry;
  EXPECT_EQ(causes(in), 0U) << "no tuner is needed out of the cut";
}

firmware::TickWindow window(std::uint32_t number) {
  firmware::TickWindow w{};
  w.number = number;
  w.ticks = number * 8U - 1U;
  return w;
}

TEST(LoadDeadlines, FeedTheWatchdogOnlyWhenBothLoopsRanInTime) {
  firmware::LoadDeadlines d;
  EXPECT_EQ(d.check(window(1), true, 0), 0U);
  EXPECT_FALSE(d.finish(1000)) << "no window before the first";
  EXPECT_EQ(d.check(window(2), true, 0), 0U);
  EXPECT_TRUE(d.finish(1000));
  EXPECT_EQ(d.check(window(2), true, 0), firmware::bit(Fault::loop_overrun)) << "a repeat";
  EXPECT_FALSE(d.finish(1000));
  EXPECT_EQ(d.check(window(4), true, 0), firmware::bit(Fault::loop_overrun)) << "a gap";
  EXPECT_EQ(d.check(window(5), false, 0), firmware::bit(Fault::loop_overrun)) << "torn";
  EXPECT_EQ(d.check(window(6), true, 0), 0U);
  EXPECT_FALSE(d.finish(20000)) << "half the period spent";
  EXPECT_EQ(d.check(window(7), true, 0), firmware::bit(Fault::loop_overrun))
      << "reported with the next window";
}

TEST(FastSupervisor, ASilentLoadLoopIsOneOverrunOnceItIsOne) {
  // Sixteen ticks without an answer are no fault and no overrun; the seventeenth is
  // both, counted once however long the silence lasts.
  for (const std::uint32_t silent : {16U, 17U, 40U}) {
    FastSupervisor s = settled();
    for (std::uint32_t n = 0; n <= silent; ++n) {
      const std::uint32_t tick = kSettledTicks + n;
      FastInputs in = healthy(tick);
      CheckContext ctx = healthy_context(tick);
      ctx.load_sequence = 3;  // the answer of tick 16, and none after it
      s.screen_tachometer(in);
      s.check(in, ctx, kConfig, kLimits);
    }
    const bool overrun = silent > 16U;
    EXPECT_EQ(s.faults().is_latched(Fault::loop_overrun), overrun) << silent;
    EXPECT_EQ(s.overruns(), overrun ? 1U : 0U) << silent;
  }
}

TEST(LoadDeadlines, TheFirstWindowIsNoOverrunWhateverItsNumber) {
  firmware::LoadDeadlines d;
  EXPECT_EQ(d.check(window(5), true, 0), 0U);
  EXPECT_EQ(d.check(window(6), true, 0), 0U);
}

// The 5 ms loop ran `ticks` ticks between two windows that follow each other.
bool fed_after(std::uint32_t ticks) {
  firmware::LoadDeadlines d;
  firmware::TickWindow w = window(1);
  d.check(w, true, 0);
  w.number = 2;
  w.ticks += ticks;
  EXPECT_EQ(d.check(w, true, 0), 0U);
  return d.finish(1000);
}

TEST(LoadDeadlines, AcceptSevenToNineTicksBetweenWindows) {
  EXPECT_FALSE(fed_after(6));
  EXPECT_TRUE(fed_after(7));
  EXPECT_TRUE(fed_after(8));
  EXPECT_TRUE(fed_after(9));
  EXPECT_FALSE(fed_after(10));
}

TEST(LoadDeadlines, AGapIsAnOverrunEvenInStep) {
  firmware::LoadDeadlines d;
  d.check(window(1), true, 0);
  firmware::TickWindow w = window(3);
  w.ticks = window(1).ticks + 8U;  // eight ticks on, but a window number skipped
  EXPECT_EQ(d.check(w, true, 0), firmware::bit(Fault::loop_overrun));
  EXPECT_FALSE(d.finish(1000));
}

TEST(LoadDeadlines, OverrunAtHalfThePeriod) {
  firmware::LoadDeadlines d;
  d.check(window(1), true, 0);
  d.check(window(2), true, 0);
  EXPECT_TRUE(d.finish(19999)) << "just under 20 ms";
  d.check(window(3), true, 0);
  EXPECT_FALSE(d.finish(20000));
}

TEST(LoadDeadlines, WantTheFiveMsLoopToHaveRunItsEightTicks) {
  firmware::LoadDeadlines d;
  d.check(window(1), true, 0);
  firmware::TickWindow w = window(2);
  w.ticks = window(1).ticks + 8U;
  EXPECT_EQ(d.check(w, true, 0), 0U);
  EXPECT_TRUE(d.finish(1000)) << "eight ticks";
  const std::uint32_t at_two = w.ticks;
  w = window(3);
  w.ticks = at_two + 17U;  // the 5 ms loop ran seventeen ticks in a window
  EXPECT_EQ(d.check(w, true, 0), 0U);
  EXPECT_FALSE(d.finish(1000));
  const std::uint32_t at_three = w.ticks;
  w = window(4);
  w.ticks = at_three + 5U;  // and five in the next
  EXPECT_EQ(d.check(w, true, 0), 0U);
  EXPECT_FALSE(d.finish(1000));
}

TEST(LoadDeadlines, ExcuseASaveStillUnderWay) {
  firmware::LoadDeadlines d;
  d.check(window(1), true, 0);
  EXPECT_EQ(d.check(window(3), true, 1), 0U) << "a save began";
  EXPECT_EQ(d.check(window(3), true, 1), 0U) << "and is still going: odd, unchanged";
  EXPECT_EQ(d.check(window(3), true, 1), 0U);
  EXPECT_EQ(d.check(window(3), true, 2), 0U) << "it ended";
  EXPECT_EQ(d.check(window(3), true, 2), 0U);
  EXPECT_EQ(d.check(window(3), true, 2), firmware::bit(Fault::loop_overrun));
}

TEST(LoadDeadlines, ExcuseTwoWindowsAfterASave) {
  firmware::LoadDeadlines d;
  d.check(window(1), true, 0);
  EXPECT_EQ(d.check(window(3), true, 2), 0U) << "out of phase after the stall";
  EXPECT_EQ(d.check(window(3), true, 2), 0U);
  EXPECT_EQ(d.check(window(3), true, 2), firmware::bit(Fault::loop_overrun))
      << "two windows later it counts again";
}

}  // namespace

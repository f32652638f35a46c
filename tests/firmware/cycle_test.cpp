// The carriage cycle (firmware/cycle.hpp) as a table: from each state, an operator
// command or one step of inputs, to the next state and the outputs of that step. The
// rows cover every transition of the diagram in docs/firmware.md (kDiagram lists them,
// and a test checks the table takes each), then the refusals and the fault reactions.
// Plain numbers: no plant, no board.
#include "firmware/cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using firmware::CarriageCycle;
using firmware::CommandResult;
using firmware::Config;
using firmware::CycleCommand;
using firmware::CycleInputs;
using firmware::CycleOutputs;
using firmware::CycleState;
using firmware::Direction;
using firmware::Reaction;
using S = CycleState;

constexpr float kDt = 0.005F;
const Config kConfig{};
constexpr float kCutSpeedRpm = 400.0F;
constexpr float kEntryCamM = 2.35F;  // loading_to_entry_m

CycleOutputs step(CarriageCycle& c, CycleInputs in) {
  return c.step(in, kConfig, kDt);
}

// The inputs of a carriage at `position_m` moving at `speed_rpm`, nothing else seen.
CycleInputs at(float position_m, float speed_rpm = 0.0F) {
  CycleInputs in;
  in.position_m = position_m;
  in.speed_rpm = speed_rpm;
  return in;
}

// A cycle brought to `target` the way the 5 ms loop would bring it, from idle with a log.
CarriageCycle reach(CycleState target) {
  CarriageCycle c;
  if (target == S::backup) {
    c.command(CycleCommand::to_backup, false);
    return c;
  }
  if (target == S::idle) {
    return c;
  }
  c.command(CycleCommand::log_loaded, false);
  c.command(CycleCommand::start, false);
  if (target == S::approach) {
    return c;
  }
  if (target == S::stopping || target == S::stopped) {
    c.command(CycleCommand::stop, false);
    if (target == S::stopped) {
      step(c, at(1.0F));
    }
    return c;
  }
  if (target == S::hold) {
    c.command(CycleCommand::hold, false);
    return c;
  }
  CycleInputs in = at(kEntryCamM, 80.0F);
  in.at_entry = true;
  step(c, in);  // entry
  if (target == S::entry) {
    return c;
  }
  in.at_entry = false;
  in.log_face = true;
  step(c, in);  // the face at kEntryCamM: the blade in the wood 0.02 m on
  in.position_m = kEntryCamM + 0.02F + 0.15F;
  in.estimator_ready = true;
  in.cut_feed_rpm = kCutSpeedRpm;
  step(c, in);  // cut
  if (target == S::cut) {
    return c;
  }
  in.current_gone = true;
  step(c, in);  // tail stop, ended by the current
  if (target == S::tail_stop) {
    return c;
  }
  step(c, at(3.5F));  // still: return to entry
  if (target == S::return_to_entry) {
    return c;
  }
  CycleInputs cam = at(kEntryCamM);
  cam.at_entry = true;
  step(c, cam);  // on the cam, still
  if (target == S::set_next_board) {
    return c;
  }
  c.command(CycleCommand::last_board, false);
  return c;  // return_to_loading
}

struct Expect {
  std::optional<Direction> direction = std::nullopt;
  std::optional<int> target_sign = std::nullopt;  // -1, 0, +1
  std::optional<bool> braking = std::nullopt;
  std::optional<bool> drive_off = std::nullopt;
  std::optional<bool> computer_in_control = std::nullopt;
  std::optional<bool> cutting = std::nullopt;
  std::optional<bool> face_missing = std::nullopt;
  std::optional<bool> entry_stalled = std::nullopt;
};

struct Row {
  std::string name;
  CycleState from;
  // Commands, then steps of inputs; the last command gets `result`, the last step's
  // outputs are checked.
  std::vector<CycleCommand> commands;
  std::vector<CycleInputs> steps;
  CycleState to;
  Expect out{};
  CommandResult result = CommandResult::accepted;
  bool faults_latched = false;
};

void PrintTo(const Row& r, std::ostream* os) {
  *os << r.name;
}

CycleInputs with(CycleInputs in, const std::function<void(CycleInputs&)>& change) {
  change(in);
  return in;
}
CycleInputs on_loading_cam() {
  return with(at(0.0F), [](auto& i) { i.at_loading = true; });
}
CycleInputs on_entry_cam(float speed_rpm = 0.0F) {
  return with(at(kEntryCamM, speed_rpm), [](auto& i) { i.at_entry = true; });
}
CycleInputs face_at(float position_m, bool estimate = false) {
  return with(at(position_m, 80.0F), [estimate](auto& i) {
    i.log_face = true;
    i.estimator_ready = estimate;
  });
}
CycleInputs cutting(float position_m, float speed_rpm) {
  return with(at(position_m, speed_rpm), [](auto& i) { i.cut_feed_rpm = kCutSpeedRpm; });
}
CycleInputs reacting(CycleInputs in, Reaction r, bool feedback_ok = true) {
  in.reaction = r;
  in.drive_feedback_ok = feedback_ok;
  return in;
}

int sign(float v) {
  return v > 0.0F ? 1 : (v < 0.0F ? -1 : 0);
}

using C = CycleCommand;
using R = CommandResult;
// The entry's face is seen at the cam; the blade is 0.02 m behind the beam, and the cut
// begins 0.15 m into the wood.
constexpr float kCutBeginsM = kEntryCamM + 0.02F + 0.15F;
constexpr float kTailM = 3.0F;  // where the tail sensor fires in the rows below

// clang-format off
const std::vector<Row> kRows = {
    // The diagram, edge by edge.
    {"computer_takes_over_at_rest_on_the_loading_cam", S::backup, {C::to_computer},
     {on_loading_cam()}, S::idle, {.direction = Direction::none, .computer_in_control = true}},
    {"loaded_then_start_approaches", S::idle, {C::log_loaded, C::start}, {at(0.1F, 0.0F)},
     S::approach, {.direction = Direction::forward, .target_sign = 1}},
    {"the_entry_cam_begins_the_entry", S::approach, {}, {on_entry_cam(80.0F)}, S::entry,
     {.direction = Direction::forward, .target_sign = 1, .cutting = false}},
    {"entry_length_and_the_estimate_begin_the_cut", S::entry, {},
     {face_at(kEntryCamM), face_at(kCutBeginsM, true)}, S::cut, {.cutting = true}},
    {"the_entry_waits_for_the_estimate", S::entry, {},
     {face_at(kEntryCamM), face_at(kCutBeginsM, false)}, S::entry, {.cutting = true}},
    {"the_cut_follows_the_load_loop", S::cut, {}, {cutting(3.0F, kCutSpeedRpm)}, S::cut,
     {.direction = Direction::forward, .target_sign = 1, .braking = true, .cutting = true}},
    {"the_tail_sensor_ends_the_cut_at_the_braking_point", S::cut, {},
     {with(cutting(kTailM, 0.0F), [](auto& i) { i.tail = true; }), cutting(kTailM + 0.41F, 0.0F),
      cutting(kTailM + 0.42F, 0.0F)},
     S::tail_stop, {.cutting = true}},
    {"the_current_at_no_load_ends_the_cut", S::cut, {},
     {with(cutting(3.0F, kCutSpeedRpm), [](auto& i) { i.current_gone = true; })}, S::tail_stop,
     {.cutting = true}},
    {"the_tail_stop_brakes", S::tail_stop, {}, {at(3.5F, 200.0F)}, S::tail_stop,
     {.direction = Direction::forward, .target_sign = 0, .braking = true}},
    {"standstill_returns_to_the_entry", S::tail_stop, {}, {at(3.5F)}, S::return_to_entry, {}},
    {"the_return_reverses", S::return_to_entry, {}, {at(3.5F, -500.0F)}, S::return_to_entry,
     {.direction = Direction::reverse, .target_sign = -1}},
    {"the_entry_cam_and_standstill_wait_for_the_next_board", S::return_to_entry, {},
     {on_entry_cam()}, S::set_next_board, {.direction = Direction::reverse, .target_sign = 0}},
    {"next_enters_the_next_board", S::set_next_board, {C::next_board}, {}, S::entry, {}},
    {"done_returns_to_loading", S::set_next_board, {C::last_board}, {}, S::return_to_loading, {}},
    {"the_loading_cam_and_standstill_end_at_idle", S::return_to_loading, {}, {on_loading_cam()},
     S::idle, {.direction = Direction::reverse, .target_sign = 0}},
    {"hold_stops_in_place", S::cut, {C::hold}, {at(3.0F, 100.0F)}, S::hold,
     {.direction = Direction::forward, .target_sign = 0, .cutting = true}},
    {"resume_goes_back_where_it_was", S::hold, {C::resume}, {}, S::approach, {}},
    {"stop_decelerates", S::cut, {C::stop}, {at(3.0F, 100.0F)}, S::stopping,
     {.direction = Direction::forward, .target_sign = 0}},
    {"standstill_ends_the_stop", S::stopping, {}, {at(1.0F)}, S::stopped,
     {.direction = Direction::none}},
    {"home_returns_to_loading", S::stopped, {C::home}, {}, S::return_to_loading, {}},
    {"backup_from_any_state", S::cut, {C::to_backup}, {at(3.0F, 100.0F)}, S::backup,
     {.computer_in_control = false}},
    {"a_backup_fault_hands_over", S::approach, {},
     {reacting(at(1.0F, 300.0F), Reaction::backup)}, S::backup, {.computer_in_control = false}},
    {"a_stopping_fault_stops", S::return_to_entry, {},
     {reacting(at(3.0F, -300.0F), Reaction::controlled_stop)}, S::stopping,
     {.direction = Direction::reverse, .target_sign = 0, .braking = false}},
    // The take-over from the backup, as step() resolves it.
    {"a_takeover_while_cutting_cuts_on", S::backup, {C::to_computer},
     {with(at(3.0F, 300.0F), [](auto& i) { i.cutting_current = true; })}, S::cut,
     {.cutting = true}},
    {"a_takeover_while_moving_stops", S::backup, {C::to_computer}, {at(1.0F, 300.0F)},
     S::stopping, {}},
    {"a_takeover_at_rest_off_the_cam_waits_stopped", S::backup, {C::to_computer}, {at(1.0F)},
     S::stopped, {.direction = Direction::none}},
    // Refusals.
    {"start_needs_a_log", S::idle, {C::start}, {}, S::idle, {}, R::log_not_loaded},
    {"start_needs_idle", S::approach, {C::start}, {}, S::approach, {}, R::wrong_state},
    {"faults_block_a_start", S::idle, {C::start}, {}, S::idle, {}, R::faults_latched, true},
    {"faults_never_block_a_stop", S::cut, {C::stop}, {}, S::stopping, {}, R::accepted, true},
    {"faults_never_block_loading", S::idle, {C::log_loaded}, {}, S::idle, {}, R::accepted, true},
    {"resume_needs_a_hold", S::cut, {C::resume}, {}, S::cut, {}, R::wrong_state},
    {"next_needs_the_entry_point", S::cut, {C::next_board}, {}, S::cut, {}, R::wrong_state},
    {"done_needs_the_entry_point", S::cut, {C::last_board}, {}, S::cut, {}, R::wrong_state},
    {"home_needs_stopped", S::idle, {C::home}, {}, S::idle, {}, R::wrong_state},
    {"computer_needs_the_backup", S::idle, {C::to_computer}, {}, S::idle, {}, R::wrong_state},
    {"loaded_only_at_idle", S::cut, {C::log_loaded}, {}, S::cut, {}, R::wrong_state},
    {"hold_at_rest_changes_nothing", S::idle, {C::hold}, {}, S::idle, {}},
    // Reactions and the entry's own checks.
    {"an_immediate_stop_without_feedback_drops_the_drive", S::cut, {},
     {reacting(at(3.0F, 300.0F), Reaction::immediate_stop, false)}, S::stopping,
     {.braking = true, .drive_off = true}},
    {"an_immediate_stop_with_feedback_brakes", S::cut, {},
     {reacting(at(3.0F, 300.0F), Reaction::immediate_stop)}, S::stopping,
     {.braking = true, .drive_off = false}},
    {"a_feed_hold_holds", S::approach, {}, {reacting(at(1.0F, 300.0F), Reaction::feed_hold)},
     S::hold, {.direction = Direction::forward, .target_sign = 0}},
    {"a_warning_changes_nothing", S::approach, {},
     {reacting(at(1.0F, 300.0F), Reaction::warn)}, S::approach, {.target_sign = 1}},
    {"no_log_face_within_reach_is_reported", S::entry, {}, {at(kEntryCamM + 0.61F, 80.0F)},
     S::entry, {.face_missing = true}},
    {"no_estimate_a_metre_into_the_log_is_reported", S::entry, {},
     {face_at(kEntryCamM), face_at(kCutBeginsM + 1.01F)}, S::entry,
     {.cutting = true, .entry_stalled = true}},
};
// clang-format on

class CycleTable : public testing::TestWithParam<Row> {};

TEST_P(CycleTable, GoesWhereTheDiagramSays) {
  const Row& r = GetParam();
  CarriageCycle c = reach(r.from);
  ASSERT_EQ(c.state(), r.from) << "the set-up did not reach " << firmware::name(r.from);
  for (std::size_t i = 0; i < r.commands.size(); ++i) {
    const bool last = i + 1 == r.commands.size();
    EXPECT_EQ(c.command(r.commands[i], r.faults_latched),
              last ? r.result : CommandResult::accepted);
  }
  CycleOutputs out;
  for (const CycleInputs& in : r.steps) {
    out = step(c, in);
  }
  EXPECT_EQ(c.state(), r.to) << firmware::name(c.state());
  const Expect& e = r.out;
  if (e.direction) {
    EXPECT_EQ(out.direction, *e.direction);
  }
  if (e.target_sign) {
    EXPECT_EQ(sign(out.target_rpm), *e.target_sign) << out.target_rpm;
  }
  if (e.braking) {
    EXPECT_EQ(out.braking, *e.braking);
  }
  if (e.drive_off) {
    EXPECT_EQ(out.drive_off, *e.drive_off);
  }
  if (e.computer_in_control) {
    EXPECT_EQ(out.computer_in_control, *e.computer_in_control);
  }
  if (e.cutting) {
    EXPECT_EQ(out.cutting, *e.cutting);
  }
  if (e.face_missing) {
    EXPECT_EQ(out.face_missing, *e.face_missing);
  }
  if (e.entry_stalled) {
    EXPECT_EQ(out.entry_stalled, *e.entry_stalled);
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, CycleTable, testing::ValuesIn(kRows),
                         [](const testing::TestParamInfo<Row>& row) { return row.param.name; });

// The transitions docs/firmware.md draws, as (from, to): from every state to backup and
// to stopping, and to hold from every moving state, are represented by one row each.
const std::set<std::pair<CycleState, CycleState>> kDiagram = {
    {S::backup, S::idle},
    {S::idle, S::approach},
    {S::approach, S::entry},
    {S::entry, S::cut},
    {S::cut, S::tail_stop},
    {S::tail_stop, S::return_to_entry},
    {S::return_to_entry, S::set_next_board},
    {S::set_next_board, S::entry},
    {S::set_next_board, S::return_to_loading},
    {S::return_to_loading, S::idle},
    {S::cut, S::hold},
    {S::hold, S::approach},
    {S::cut, S::stopping},
    {S::stopping, S::stopped},
    {S::stopped, S::return_to_loading},
    {S::cut, S::backup},
    {S::approach, S::backup},
    {S::return_to_entry, S::stopping},
};

TEST(CycleTable, TakesEveryTransitionOfTheDiagram) {
  std::set<std::pair<CycleState, CycleState>> taken;
  for (const Row& r : kRows) {
    if (r.from != r.to) {
      taken.insert({r.from, r.to});
    }
  }
  for (const auto& edge : kDiagram) {
    EXPECT_EQ(taken.count(edge), 1U)
        << firmware::name(edge.first) << " -> " << firmware::name(edge.second);
  }
}

// The tail stop after the tail sensor ends just past the exit: the board is sawn
// through, and the carriage stands 2 cm past it.
TEST(CycleTable, TheTailStopEndsTwoCentimetresPastTheExit) {
  CarriageCycle c = reach(S::cut);
  step(c, with(cutting(kTailM, 0.0F), [](auto& i) { i.tail = true; }));
  step(c, cutting(kTailM + 0.42F, 0.0F));
  ASSERT_EQ(c.state(), S::tail_stop);
  EXPECT_TRUE(c.last_end_by_tail_sensor());
  EXPECT_FALSE(c.tail_disagreement());
  EXPECT_EQ(c.boards_cut(), 1U);
  // From the face, 0.02 m behind the beam, to the tail's exit 0.40 m past the sensor.
  EXPECT_NEAR(c.last_board_length_m(), kTailM + 0.40F - kEntryCamM - 0.02F, 1e-5F);
}

TEST(CycleTable, TheCurrentAloneEndingACutDisagreesWithTheTailSensor) {
  CarriageCycle c = reach(S::tail_stop);
  EXPECT_FALSE(c.last_end_by_tail_sensor());
  EXPECT_TRUE(c.tail_disagreement());
}

// A plane the scan has leaving the wood before the tail: the current's fall ends the
// board where the wood does, wherever that is, and the tail sensor has nothing to say.
TEST(CycleTable, ACutThatEndsInAirEndsByTheCurrentWithoutDisagreeing) {
  CarriageCycle c = reach(S::cut);
  step(c, with(cutting(2.0F, kCutSpeedRpm), [](auto& i) {
         i.air_from_m = 2.6F;
         i.current_gone = true;
       }));
  ASSERT_EQ(c.state(), S::tail_stop);
  EXPECT_FALSE(c.last_end_by_tail_sensor());
  EXPECT_FALSE(c.tail_disagreement());
  EXPECT_EQ(c.boards_cut(), 1U);
  EXPECT_NEAR(c.last_board_length_m(), 2.0F - kEntryCamM - 0.02F, 1e-5F);
}

// A plane that enters the log partway along (a tapered log's opening cut): through the
// air the carriage runs as on the approach, down to the entry feed before the scanned
// wood; the entry's length and its give-up distance count from the wood.
TEST(CycleTable, APlaneThatEntersTheLogPartwayCrossesTheAirFasterAndEntersAtTheWood) {
  CarriageCycle c = reach(S::entry);
  constexpr float kWoodM = 1.0F;
  constexpr float kFaceM = kEntryCamM;
  step(c, with(at(kFaceM, 80.0F), [](auto& i) { i.log_face = true; }));
  const auto blade_at = [&](float cut_m, float speed_rpm) {
    CycleInputs in = at(kFaceM + 0.02F + cut_m, speed_rpm);
    in.log_face = true;
    in.wood_from_m = kWoodM;
    in.cut_feed_rpm = kCutSpeedRpm;
    return in;
  };
  const float entry_rpm = firmware::entry_rpm(kConfig);
  CycleOutputs out = step(c, blade_at(0.1F, 300.0F));
  EXPECT_FALSE(out.cutting);
  EXPECT_TRUE(out.in_air);                      // the drive's entry cap is off
  EXPECT_GT(out.target_rpm, 2.0F * entry_rpm);  // well over the entry feed in the air
  // Far from it, at the cut's feed limit: over the approach feed.
  out = step(c, blade_at(0.3F, 600.0F));
  EXPECT_FLOAT_EQ(out.target_rpm,
                  firmware::rpm_from_m_min(kConfig.max_cut_feed_m_min, kConfig.feed_per_rpm_m_s));
  EXPECT_GT(kConfig.max_cut_feed_m_min, kConfig.approach_feed_m_min);
  // Close to the wood (its 5 cm margin and the 3 cm to settle), at the entry feed already.
  out = step(c, blade_at(kWoodM - 0.08F, entry_rpm));
  EXPECT_FALSE(out.cutting);
  EXPECT_FLOAT_EQ(out.target_rpm, entry_rpm);
  // A load in the air (the log wider than scanned) takes the entry feed at once.
  out = step(c, with(blade_at(0.3F, 300.0F), [](auto& i) { i.cutting_current = true; }));
  EXPECT_FLOAT_EQ(out.target_rpm, entry_rpm);
  EXPECT_FALSE(out.in_air);
  // The estimate is ready, but the entry's length is from the wood.
  out = step(c, with(blade_at(0.5F, entry_rpm), [](auto& i) { i.estimator_ready = true; }));
  EXPECT_EQ(c.state(), S::entry);
  EXPECT_FALSE(out.entry_stalled);
  out = step(c, blade_at(kWoodM + 0.05F, entry_rpm));
  EXPECT_TRUE(out.cutting);
  EXPECT_FALSE(out.in_air);
  EXPECT_FLOAT_EQ(out.target_rpm, entry_rpm);
  EXPECT_EQ(c.state(), S::entry);
  out =
      step(c, with(blade_at(kWoodM + 0.16F, entry_rpm), [](auto& i) { i.estimator_ready = true; }));
  EXPECT_EQ(c.state(), S::cut);
}

// A scanned pass whose load is too faint for the entry's batch past its entry (a plane
// near the bark): the feed doubles every 10 cm up to the approach feed, holds once the
// load counts, and a loaded saw takes the entry feed at once. Without a scan, or before
// the entry's length, the entry feed holds.
TEST(CycleTable, AFaintSliverPastAScannedEntryStepsTheFeedUp) {
  CarriageCycle c = reach(S::entry);
  step(c, with(at(kEntryCamM, 80.0F), [](auto& i) { i.log_face = true; }));
  const float entry = firmware::entry_rpm(kConfig);
  const float cap = firmware::rpm_from_m_min(kConfig.approach_feed_m_min, kConfig.feed_per_rpm_m_s);
  const auto blade_at = [&](float cut_m, bool scanned) {
    CycleInputs in = at(kEntryCamM + 0.02F + cut_m, entry);
    in.log_face = true;
    in.faint_load = true;
    in.plane_scanned = scanned;
    in.cut_feed_rpm = kCutSpeedRpm;
    return in;
  };
  CycleOutputs out = step(c, blade_at(0.10F, true));
  EXPECT_FLOAT_EQ(out.target_rpm, entry) << "within the entry's length";
  EXPECT_FALSE(out.sliver);
  out = step(c, blade_at(0.20F, false));
  EXPECT_FLOAT_EQ(out.target_rpm, entry) << "no scan: perhaps air";
  out = step(c, blade_at(0.16F, true));
  EXPECT_FLOAT_EQ(out.target_rpm, 2.0F * entry);
  EXPECT_TRUE(out.sliver);
  out = step(c, blade_at(0.20F, true));
  EXPECT_FLOAT_EQ(out.target_rpm, 2.0F * entry) << "not 10 cm on";
  out = step(c, blade_at(0.27F, true));
  EXPECT_FLOAT_EQ(out.target_rpm, 4.0F * entry);
  out = step(c, blade_at(0.38F, true));
  EXPECT_FLOAT_EQ(out.target_rpm, std::min(8.0F * entry, cap));
  out = step(c, with(blade_at(0.60F, true), [](auto& i) { i.faint_load = false; }));
  EXPECT_FLOAT_EQ(out.target_rpm, std::min(8.0F * entry, cap)) << "held for the batch";
  out = step(c, with(blade_at(0.61F, true), [](auto& i) { i.cutting_current = true; }));
  EXPECT_FLOAT_EQ(out.target_rpm, entry) << "a loaded saw";
  EXPECT_FALSE(out.sliver);
  EXPECT_EQ(c.state(), S::entry);
}

// A plane that cuts the entry face: never in the air, the entry feed from the face on.
TEST(CycleTable, APlaneThroughTheFaceIsNeverInTheAir) {
  CarriageCycle c = reach(S::entry);
  step(c, with(at(kEntryCamM, 80.0F), [](auto& i) { i.log_face = true; }));
  CycleInputs in = at(kEntryCamM + 0.01F, 136.0F);  // the blade 1 cm before the face
  in.log_face = true;
  in.cut_feed_rpm = kCutSpeedRpm;
  const CycleOutputs out = step(c, in);
  EXPECT_FALSE(out.in_air);
  EXPECT_FALSE(out.cutting);
  EXPECT_FLOAT_EQ(out.target_rpm, firmware::entry_rpm(kConfig));
}

TEST(CycleTable, AnEntryPartwayAlongStallsOnlyPastItsWood) {
  CarriageCycle c = reach(S::entry);
  step(c, with(at(kEntryCamM, 80.0F), [](auto& i) { i.log_face = true; }));
  CycleInputs in = at(kEntryCamM + 0.02F + 2.0F, 136.0F);
  in.log_face = true;
  in.wood_from_m = 1.0F;
  EXPECT_FALSE(step(c, in).entry_stalled);  // 1.0 m of wood, the give-up is 1.15 m in
  in.position_m += 0.2F;
  EXPECT_TRUE(step(c, in).entry_stalled);
}

}  // namespace

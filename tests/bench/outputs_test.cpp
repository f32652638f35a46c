// The verdict on a run, and the files it leaves.
#include "bench/outputs.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "bench/run.hpp"
#include "rig/simulated_saw.hpp"

#include "paper_scenario.hpp"

namespace {

bench::RunResult completed() {
  bench::RunResult r;
  r.returned = true;
  r.metrics.cut_complete = true;
  return r;
}

TEST(Verdict, ACompleteCycleWithoutStoppingFaultsPasses) {
  const auto s = saw::test::paper_scenario();
  EXPECT_EQ(bench::verdict(completed(), s), "");
  auto warned = completed();
  warned.faults = {"tail_sensor_disagree"};  // a warning does not stop the cut
  EXPECT_EQ(bench::verdict(warned, s), "");
}

TEST(Verdict, AnUnprovokedStopOrAnIncompleteCycleFails) {
  const auto s = saw::test::paper_scenario();
  auto tripped = completed();
  tripped.faults = {"saw_jam"};
  EXPECT_NE(bench::verdict(tripped, s).find("saw_jam"), std::string::npos);
  auto short_cut = completed();
  short_cut.metrics.cut_complete = false;
  EXPECT_NE(bench::verdict(short_cut, s), "");
  auto no_return = completed();
  no_return.returned = false;
  EXPECT_NE(bench::verdict(no_return, s), "");
  auto refused = completed();
  refused.error = "'SET x 1' was refused";
  EXPECT_EQ(bench::verdict(refused, s), refused.error);
}

TEST(Verdict, AProvokedFaultMustHappenAndIsThenAPass) {
  auto s = saw::test::paper_scenario();
  s.expected_faults = {"saw_jam"};
  bench::RunResult tripped;  // stopped in the cut: neither complete nor returned
  tripped.faults = {"saw_jam"};
  EXPECT_EQ(bench::verdict(tripped, s), "");
  EXPECT_NE(bench::verdict(completed(), s).find("did not happen"), std::string::npos);
  tripped.faults.emplace_back("emergency_stop");
  EXPECT_NE(bench::verdict(tripped, s).find("emergency_stop"), std::string::npos);
  s.expected_faults = {"saw_jam", "no_such_fault"};
  EXPECT_EQ(bench::unknown_fault_names(s), "no_such_fault");
}

TEST(ScenarioJson, ReadsBackAsTheSameScenario) {
  auto s = saw::test::paper_scenario();
  s.log.hardness_profile = {{0.0, 1.0}, {2.0, 1.2}};
  s.expected_faults = {"saw_jam"};
  const auto back = plant_sim::parse_scenario(bench::scenario_json(s).dump());
  ASSERT_TRUE(back.scenario) << back.error;
  const auto& b = *back.scenario;
  EXPECT_EQ(b.name, s.name);
  EXPECT_EQ(b.log.length_m, s.log.length_m);
  EXPECT_EQ(b.log.exit_diameter_cm, s.log.exit_diameter_cm);
  ASSERT_EQ(b.log.knots.size(), 1U);
  EXPECT_EQ(b.log.knots[0].hardness, s.log.knots[0].hardness);
  ASSERT_EQ(b.log.hardness_profile.size(), 2U);
  EXPECT_EQ(b.log.hardness_profile[1].factor, 1.2);
  EXPECT_EQ(b.saw.load_coefficient_a_per_rpm_cm, s.saw.load_coefficient_a_per_rpm_cm);
  EXPECT_EQ(b.sensors.seed, s.sensors.seed);
  EXPECT_EQ(b.expected_faults, s.expected_faults);
}

// A whole log keeps its stem, its radial hardness, its whorls and its setworks.
TEST(ScenarioJson, AWholeLogReadsBackWhole) {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/whorled-log.json");
  ASSERT_TRUE(load.scenario) << load.error;
  const plant_sim::LogSpec& log = load.scenario->log;
  const auto back = plant_sim::parse_scenario(bench::scenario_json(*load.scenario).dump());
  ASSERT_TRUE(back.scenario) << back.error;
  const plant_sim::LogSpec& b = back.scenario->log;
  EXPECT_EQ(b.ovality, log.ovality);
  ASSERT_EQ(b.radial_hardness.size(), log.radial_hardness.size());
  EXPECT_EQ(b.radial_hardness[2].factor, log.radial_hardness[2].factor);
  ASSERT_EQ(b.whorls.size(), log.whorls.size());
  ASSERT_EQ(b.whorls[3].branches.size(), log.whorls[3].branches.size());
  EXPECT_EQ(b.whorls[3].branches[4].rise_deg, log.whorls[3].branches[4].rise_deg);
  EXPECT_EQ(b.whorls[1].branches[2].azimuth_deg, log.whorls[1].branches[2].azimuth_deg);
  ASSERT_TRUE(b.setworks);
  EXPECT_EQ(b.setworks->boards_cm, log.setworks->boards_cm);
  EXPECT_EQ(b.setworks->first_offset_cm, log.setworks->first_offset_cm);
  EXPECT_EQ(b.setworks->kerf_cm, log.setworks->kerf_cm);
  const auto paper =
      plant_sim::parse_scenario(bench::scenario_json(saw::test::paper_scenario()).dump());
  ASSERT_TRUE(paper.scenario);
  EXPECT_TRUE(paper.scenario->log.single_pass_law()) << "no whole-log keys for a single pass";
}

TEST(TraceCsv, EveryRowHasEveryColumn) {
  bench::RunResult r;
  bench::TraceRow row{};
  row.state = "cut";
  row.faults = 0x14;
  row.true_x_m = 1.25;
  r.trace = {row, row};
  std::ostringstream out;
  bench::write_trace_csv(r, out);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  const auto columns = std::count(line.begin(), line.end(), ',');
  EXPECT_EQ(line.rfind("time_s,state,", 0), 0U);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    EXPECT_NE(line.find(",cut,"), std::string::npos);
    EXPECT_NE(line.find(",14,1.25,"), std::string::npos);  // faults in hex, then true x
  }
  EXPECT_EQ(rows, 2);
}

TEST(LinkLog, MarksEachLinesDirectionAndTime) {
  std::ostringstream out;
  bench::write_link_log({{100, true, "COMPUTER"}, {105, false, "OK"}, {12345, true, "START"}}, out);
  EXPECT_EQ(out.str(), "    100 > COMPUTER\n    105 < OK\n  12345 > START\n");
}

struct LoggedLine {
  std::int64_t time_ms = 0;
  char direction = ' ';
  std::string text;
};

// link.log as a reader takes it: time, direction, and the line as it went.
std::vector<LoggedLine> read_link_log(const std::string& text) {
  std::vector<LoggedLine> lines;
  std::istringstream in(text);
  LoggedLine l;
  while (in >> l.time_ms >> l.direction) {
    in.get();  // the one space before the line
    std::getline(in, l.text);
    lines.push_back(l);
  }
  return lines;
}

TEST(LinkLog, HoldsTheWholeSetUpInOrderAndNoTelemetry) {
  const auto r = bench::run_scenario(saw::test::paper_scenario(), bench::Controller::self_tuning);
  ASSERT_TRUE(r.error.empty()) << r.error;
  std::ostringstream out;
  bench::write_link_log(r.link_log, out);
  const auto lines = read_link_log(out.str());
  ASSERT_GE(lines.size(), 4U);
  EXPECT_EQ(lines.front().direction, '>');
  EXPECT_EQ(lines.front().text, "COMPUTER");
  // Each line sent has its one reply before the next is sent, and time never runs back.
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].direction, i % 2 == 0 ? '>' : '<') << i << ": " << lines[i].text;
    EXPECT_NE(lines[i].text.rfind("T ", 0), 0U) << "telemetry in the link log";
    if (i > 0) {
      EXPECT_GE(lines[i].time_ms, lines[i - 1].time_ms);
    }
  }
  // The cut through the pith, the setworks' plane.
  EXPECT_EQ(lines[lines.size() - 2].text, "START 0");
  EXPECT_EQ(lines.back().text, "OK");
}

TEST(LinkLog, ReplaysToTheSameReplies) {
  const auto s = saw::test::paper_scenario();
  const auto r = bench::run_scenario(s, bench::Controller::fixed_pid);
  std::ostringstream out;
  bench::write_link_log(r.link_log, out);
  const auto logged = read_link_log(out.str());
  // A fresh firmware on the same log, sent the logged lines at their logged times.
  rig::SimulatedSaw saw(s);
  ASSERT_EQ(saw.boot(), hal::Status::ok);
  double last_sent_s = 0.0;
  for (std::size_t i = 0; i + 1 < logged.size(); i += 2) {
    const auto now_ms = saw.board().now().since_boot().count_us() / 1000;
    ASSERT_LE(now_ms, logged[i].time_ms);
    saw.run_for_ms(static_cast<int>(logged[i].time_ms - now_ms));
    last_sent_s = saw.plant().truth().time_s;
    EXPECT_EQ(saw.command(logged[i].text), logged[i + 1].text) << logged[i].text;
    EXPECT_EQ(saw.board().now().since_boot().count_us() / 1000, logged[i + 1].time_ms);
  }
  // And the cut that the last line (START) began is the logged run's, to the millisecond.
  ASSERT_TRUE(r.returned);
  saw.run_until([&] { return saw.state() == firmware::CycleState::set_next_board; }, 60.0);
  EXPECT_NEAR(saw.plant().truth().time_s - last_sent_s, r.sim_time_s, 1e-9);
}

TEST(PlotScript, MarksTheEntryAndEveryKnot) {
  auto s = saw::test::paper_scenario();
  s.log.knots.push_back({2.5, 0.1, 1.5});
  const std::string g =
      bench::plot_script(s, bench::Controller::self_tuning, {8.0, 0.15, 80.0, 17.9}, "out dir");
  EXPECT_NE(g.find("set output 'out dir/trace.png'"), std::string::npos);
  EXPECT_NE(g.find("rect from 0, graph 0 to 0.15"), std::string::npos);  // entry
  EXPECT_NE(g.find("rect from 1.2, graph 0 to 1.26"), std::string::npos);
  EXPECT_NE(g.find("rect from 2.5, graph 0 to 2.6"), std::string::npos);
  EXPECT_NE(g.find("multiplot layout 3,1"), std::string::npos);
}

}  // namespace

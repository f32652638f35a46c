// The verdict on a run, and the files it leaves.
#include "bench/outputs.hpp"

#include <gtest/gtest.h>

#include <sstream>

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
  tripped.faults = {"overcurrent"};
  EXPECT_NE(bench::verdict(tripped, s).find("overcurrent"), std::string::npos);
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
  s.expected_faults = {"overcurrent"};
  bench::RunResult tripped;  // stopped in the cut: neither complete nor returned
  tripped.faults = {"overcurrent"};
  EXPECT_EQ(bench::verdict(tripped, s), "");
  EXPECT_NE(bench::verdict(completed(), s).find("did not happen"), std::string::npos);
  tripped.faults.emplace_back("emergency_stop");
  EXPECT_NE(bench::verdict(tripped, s).find("emergency_stop"), std::string::npos);
  s.expected_faults = {"overcurrent", "no_such_fault"};
  EXPECT_EQ(bench::unknown_fault_names(s), "no_such_fault");
}

TEST(ScenarioJson, ReadsBackAsTheSameScenario) {
  auto s = saw::test::paper_scenario();
  s.log.hardness_profile = {{0.0, 1.0}, {2.0, 1.2}};
  s.expected_faults = {"overcurrent"};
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

// The operator link: every command, and every class of bad input (docs/protocol.md).
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>

#include "firmware/parameter_table.hpp"
#include "sim_firmware.hpp"

namespace {

using firmware::CycleState;

class Protocol : public testing::Test {
 protected:
  void SetUp() override { sim_.power_up(); }
  saw::test::SimFirmware sim_{saw::test::paper_scenario()};
};

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST_F(Protocol, InformationCommands) {
  EXPECT_EQ(sim_.command("VERSION"), std::string("OK ") + firmware::kVersion);
  EXPECT_EQ(sim_.command("version"), std::string("OK ") + firmware::kVersion);  // any case
  EXPECT_EQ(sim_.command("PING"), "OK pong");
  const std::string status = sim_.command("STATUS");
  EXPECT_TRUE(starts_with(status, "OK state=backup computer=0 position_m=")) << status;
  EXPECT_NE(status.find("faults=none"), std::string::npos) << status;
  // Nothing identified yet: the nominal no-load current and lags.
  EXPECT_NE(status.find(" no_load_a=18.00 tj_s=0.150 tn_s=0.0300 "), std::string::npos) << status;
  EXPECT_EQ(sim_.command("FAULTS"), "OK none");
  EXPECT_EQ(sim_.command("LOG"), "OK count=0");
}

TEST_F(Protocol, GetSetAndTheirErrors) {
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), "OK current_setpoint_a=17.9 A");
  EXPECT_EQ(sim_.command("SET current_setpoint_a 16.5"), "OK current_setpoint_a=16.5");
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), "OK current_setpoint_a=16.5 A");
  EXPECT_EQ(sim_.command("SET current_setpoint_a 99"),
            "ERR 3 out of range: current_setpoint_a in [1, 60]");
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), "OK current_setpoint_a=16.5 A");  // kept
  EXPECT_EQ(sim_.command("SET current_setpoint_a 1x"), "ERR 2 bad number");
  EXPECT_EQ(sim_.command("SET current_setpoint_a nan"), "ERR 2 bad number");
  EXPECT_EQ(sim_.command("SET entry_feed_m_min 9"),
            "ERR 3 out of range: entry_feed_m_min in [1, 8]");
  EXPECT_EQ(sim_.command("SET entry_samples 8.5"),
            "ERR 3 not a whole number: entry_samples in [1, 64]");
  EXPECT_EQ(sim_.command("SET min_cut_feed_m_min 30"), "OK min_cut_feed_m_min=30");
  EXPECT_EQ(sim_.command("SET max_cut_feed_m_min 20"), "ERR 13 inconsistent with the other feeds");
  EXPECT_EQ(sim_.command("SET kj_min_a_per_rpm 0.05"),
            "ERR 13 inconsistent with kj_min < kj_initial < kj_max");
  EXPECT_EQ(sim_.command("SET no_such_thing 1"), "ERR 8 unknown parameter");
  EXPECT_EQ(sim_.command("GET no_such_thing"), "ERR 8 unknown parameter");
  EXPECT_EQ(sim_.command("SET current_setpoint_a"), "ERR 6 wrong number of arguments");
  EXPECT_EQ(sim_.command("GET"), "ERR 6 wrong number of arguments");
}

// The load PID's p0 in use 1 m into the paper's log (from telemetry), after a setting.
double p0_one_metre_in(const std::string& setting) {
  saw::test::SimFirmware sim(saw::test::paper_scenario());
  sim.ready_to_start();
  EXPECT_EQ(sim.command(setting).rfind("OK", 0), 0U) << setting;
  EXPECT_EQ(sim.command("TELEMETRY ON"), "OK telemetry on");
  EXPECT_EQ(sim.command("START"), "OK");
  EXPECT_TRUE(sim.run_until([&] { return sim.plant().truth().cut_position_m > 1.0; }, 30.0));
  std::istringstream line(sim.telemetry().back());
  std::string field;
  for (int i = 0; i < 9; ++i) {  // T time state position feed I setpoint K_j p0
    line >> field;
  }
  return std::stod(field);
}

TEST_F(Protocol, ATuningParameterRebuildsTheTuner) {
  EXPECT_EQ(sim_.command("SET horizon_samples 60"), "OK horizon_samples=60");
  EXPECT_EQ(sim_.command("GET horizon_samples"), "OK horizon_samples=60 ticks");
  const double p0 = p0_one_metre_in("PING");
  EXPECT_EQ(p0_one_metre_in("SET control_weight 1"), p0);  // the default again
  // Ten times the control weight: a much gentler PID, from the table rebuilt for it.
  EXPECT_LT(p0_one_metre_in("SET control_weight 5"), 0.7 * p0);
}

TEST_F(Protocol, ParamsListsEveryParameterWithUnitAndLimits) {
  EXPECT_EQ(sim_.command("PARAMS"), "OK count=" + std::to_string(firmware::kParameterCount));
  sim_.run_for_ms(5);
  const auto lines = sim_.take_lines();
  ASSERT_EQ(lines.size(), firmware::kParameterCount);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_TRUE(starts_with(lines[i], std::string("OK ") + firmware::kParameters[i].name + "="))
        << lines[i];
    EXPECT_NE(lines[i].find(" ["), std::string::npos);
  }
}

TEST_F(Protocol, SaveDefaultsAndReloadAfterARestart) {
  EXPECT_EQ(sim_.command("SET current_setpoint_a 15"), "OK current_setpoint_a=15");
  EXPECT_EQ(sim_.command("SAVE"), "OK saved sequence=1");
  EXPECT_EQ(sim_.command("DEFAULTS"), "OK defaults");
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), "OK current_setpoint_a=17.9 A");
  sim_.power_cycle();
  EXPECT_EQ(sim_.firmware().boot_store_outcome(), firmware::StoreOutcome::loaded);
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), "OK current_setpoint_a=15 A");
}

TEST_F(Protocol, CycleCommandsAnswerForTheirState) {
  // In the backup state nothing but a take-over (and stop, hold, reset) makes sense.
  EXPECT_EQ(sim_.command("START"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("NEXT"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("DONE"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("HOME"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("RESUME"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("RESET"), "OK");
  EXPECT_EQ(sim_.command("COMPUTER"), "OK");
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.state(), CycleState::idle);
  EXPECT_EQ(sim_.command("COMPUTER"), "ERR 5 not allowed in this state");
  EXPECT_EQ(sim_.command("LOADED"), "OK");
  EXPECT_EQ(sim_.command("START"), "OK");
  sim_.run_for_ms(500);
  EXPECT_EQ(sim_.state(), CycleState::approach);
  EXPECT_EQ(sim_.command("HOLD"), "OK");
  sim_.run_until([&] { return std::abs(sim_.plant().truth().speed_rpm) < 1.0; }, 3.0);
  EXPECT_EQ(sim_.state(), CycleState::hold);
  EXPECT_EQ(sim_.command("RESUME"), "OK");
  sim_.run_for_ms(300);
  EXPECT_EQ(sim_.state(), CycleState::approach);
  EXPECT_GT(sim_.plant().truth().speed_rpm, 50.0);
  EXPECT_EQ(sim_.command("STOP"), "OK");
  sim_.run_until([&] { return sim_.state() == CycleState::stopped; }, 3.0);
  EXPECT_EQ(sim_.state(), CycleState::stopped);
  EXPECT_EQ(sim_.command("HOME"), "OK");
  ASSERT_TRUE(sim_.run_until([&] { return sim_.state() == CycleState::idle; }, 20.0));
  EXPECT_NEAR(sim_.plant().truth().position_m, 0.0, 0.03);
  EXPECT_EQ(sim_.command("BACKUP"), "OK");
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.state(), CycleState::backup);
  EXPECT_FALSE(sim_.board().outputs().computer_selected);
}

TEST_F(Protocol, ResetReportsFaultsWhoseCauseRemains) {
  sim_.plant().console().emergency_stop = true;
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("FAULTS"), "OK emergency_stop,drive_not_ready");
  EXPECT_EQ(sim_.command("RESET"), "ERR 11 faults remain: emergency_stop drive_not_ready");
  sim_.plant().console().emergency_stop = false;
  sim_.run_for_ms(20);
  EXPECT_EQ(sim_.command("RESET"), "OK");
  EXPECT_EQ(sim_.command("FAULTS"), "OK none");
}

TEST_F(Protocol, ShortcutsForOverrideMonitorTelemetryAndRemote) {
  EXPECT_EQ(sim_.command("OVERRIDE 80"), "OK feed_override_percent=80");
  EXPECT_EQ(sim_.command("OVERRIDE 120"), "ERR 3 out of range: feed_override_percent in [10, 100]");
  EXPECT_EQ(sim_.command("MONITOR ON"), "OK monitor_only=1");
  EXPECT_EQ(sim_.command("MONITOR OFF"), "OK monitor_only=0");
  EXPECT_EQ(sim_.command("MONITOR MAYBE"), "ERR 6 expects ON or OFF");
  EXPECT_EQ(sim_.command("REMOTE ON"), "OK remote on");
  EXPECT_EQ(sim_.command("REMOTE OFF"), "OK remote off");
  EXPECT_EQ(sim_.command("TELEMETRY ON"), "OK telemetry on");
  sim_.run_for_ms(400);
  const auto on = sim_.telemetry().size();
  EXPECT_GE(on, 9U);  // 25 lines a second
  EXPECT_LE(on, 11U);
  EXPECT_EQ(sim_.command("TELEMETRY OFF"), "OK telemetry off");
  sim_.run_for_ms(400);
  EXPECT_LE(sim_.telemetry().size(), on + 2U);
  // T time_ms state position_m feed_m_min current_a setpoint_a kj p0 p1 p2 faults i0 measure
  //   load_lag_s speed_lag_s
  const std::string line = sim_.telemetry().back();
  int fields = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    fields += (i == line.size() || line[i] == ' ') ? 1 : 0;
  }
  EXPECT_EQ(fields, 16) << line;
}

// LOADED's scanned log and START's plane give the pass its height, and the gullet limit
// follows (control/gullet_limit.hpp); a plane that misses the log's exit end is refused.
TEST_F(Protocol, TheScannedLogAndThePlaneSetTheGulletLimit) {
  ASSERT_EQ(sim_.command("COMPUTER"), "OK");
  sim_.run_for_ms(50);
  const auto gullet = [&] {
    const std::string status = sim_.command("STATUS");
    const std::size_t at = status.find(" gullet_m_min=");
    return at == std::string::npos ? status
                                   : status.substr(at + 14, status.find(' ', at + 1) - at - 14);
  };
  EXPECT_EQ(gullet(), "none");
  EXPECT_EQ(sim_.command("LOADED 4 40 46"), "OK");
  EXPECT_EQ(sim_.command("START 23"), "ERR 3 plane outside the scanned log");  // air at 46 cm
  sim_.run_for_ms(100);
  EXPECT_EQ(sim_.state(), CycleState::idle);
  EXPECT_EQ(gullet(), "none");
  EXPECT_EQ(sim_.command("START -15"), "OK");
  sim_.run_for_ms(200);
  // Before the face the tallest cut ahead is the entry end's chord on a log the scanner's
  // 5 mm larger, 2 sqrt(20.25^2 - 15^2) = 27.21 cm: a 0.898 mm bite fills 0.6 of
  // 407 mm^2, and 35 m/s over a 44.5 mm pitch makes that 0.706 m/s, held 2 % under for
  // the speed loop.
  EXPECT_EQ(gullet(), "41.5");
  EXPECT_EQ(sim_.command("STOP"), "OK");
  sim_.run_until([&] { return sim_.state() == CycleState::stopped; }, 3.0);
  EXPECT_EQ(sim_.command("HOME"), "OK");
  ASSERT_TRUE(sim_.run_until([&] { return sim_.state() == CycleState::idle; }, 20.0));
  // A new log has no plane until its pass starts.
  EXPECT_EQ(sim_.command("LOADED 4 40 46"), "OK");
  sim_.run_for_ms(100);
  EXPECT_EQ(gullet(), "none");
  EXPECT_EQ(sim_.command("SET gullet_fill 0"), "OK gullet_fill=0");
  EXPECT_EQ(sim_.command("START 0"), "OK");
  sim_.run_for_ms(200);
  EXPECT_EQ(gullet(), "none");  // switched off
}

// An oval log's widths across the planes place them; its largest diameters, the height
// along them, still give the cut's height.
TEST_F(Protocol, AnOvalLogsWidthsPlaceThePlanes) {
  ASSERT_EQ(sim_.command("COMPUTER"), "OK");
  sim_.run_for_ms(50);
  EXPECT_EQ(sim_.command("LOADED 4 40 46 36 42"), "OK");
  EXPECT_EQ(sim_.command("START 21.5"), "ERR 3 plane outside the scanned log");  // 42 cm wide
  EXPECT_EQ(sim_.command("START -15"), "OK");
  sim_.run_for_ms(200);
  // The entry end's chord on the log 5 mm larger is 40.5 sqrt(1 - (30 / 36.5)^2) =
  // 23.07 cm, not the round 27.21: a 1.059 mm bite, 0.833 m/s, held 2 % under.
  const std::string status = sim_.command("STATUS");
  EXPECT_NE(status.find(" gullet_m_min=49.0"), std::string::npos) << status;
}

TEST_F(Protocol, BadInputGetsAnErrorAndChangesNothing) {
  const std::string before = sim_.command("GET current_setpoint_a");
  EXPECT_EQ(sim_.command("FLY"), "ERR 1 unknown command");
  EXPECT_EQ(sim_.command(std::string(200, 'A')), "ERR 4 line too long");
  EXPECT_EQ(sim_.command("SET current_setpoint_a 10 11 12 13 14"), "ERR 6 too many words");
  EXPECT_EQ(sim_.command("SET current_setpoint_a 10 11"), "ERR 6 wrong number of arguments");
  EXPECT_EQ(sim_.command("STOP now"), "ERR 6 takes no argument");
  EXPECT_EQ(sim_.command("START now"), "ERR 2 bad number");
  EXPECT_EQ(sim_.command("START 5 6"), "ERR 6 wrong number of arguments");
  EXPECT_EQ(sim_.command("START 120"), "ERR 3 out of range");
  EXPECT_EQ(sim_.command("LOADED 4 40"), "ERR 6 wrong number of arguments");
  EXPECT_EQ(sim_.command("LOADED 4 40 46 38"), "ERR 6 wrong number of arguments");
  EXPECT_EQ(sim_.command("LOADED 4 40 46 38 44 1"), "ERR 6 too many words");
  EXPECT_EQ(sim_.command("LOADED 4 40 46 38 300"), "ERR 3 out of range");
  EXPECT_EQ(sim_.command("LOADED 4 40 nan"), "ERR 2 bad number");
  EXPECT_EQ(sim_.command("LOADED 0.05 40 46"), "ERR 3 out of range");
  sim_.inject({'S', 'E', 'T', 0x00, 0xFF, 0x1B, '\n'});
  sim_.run_for_ms(10);
  const auto lines = sim_.take_lines();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "ERR 7 binary data");
  EXPECT_EQ(sim_.command(""), "(no reply)");  // an empty line is not a command
  EXPECT_EQ(sim_.command("GET current_setpoint_a"), before);
  EXPECT_EQ(sim_.state(), CycleState::backup);
}

TEST_F(Protocol, AFloodOfGarbageNeitherBlocksTheLoopsNorOverflows) {
  std::mt19937 rng(17);
  std::vector<std::uint8_t> junk(3000);
  for (auto& b : junk) {
    b = static_cast<std::uint8_t>(rng());
  }
  const auto ticks_before = sim_.board().speed_loop_timer().fired();
  for (int round = 0; round < 5; ++round) {
    sim_.inject(junk);
    sim_.run_for_ms(200);
  }
  EXPECT_EQ(sim_.board().speed_loop_timer().fired() - ticks_before, 200U);  // every 5 ms ran
  EXPECT_EQ(sim_.board().watchdog().missed_services(), 0U);
  EXPECT_EQ(sim_.state(), CycleState::backup);
  EXPECT_EQ(sim_.window().faults, 0U);
  // And the link still works afterwards.
  sim_.inject({'\n'});  // ends the last, overlong garbage line (ERR 4)
  sim_.run_for_ms(5);
  sim_.take_lines();
  EXPECT_EQ(sim_.command("PING"), "OK pong");
}

}  // namespace

// The supervisor when a converter fails its reads (a conversion timeout): each channel
// hands over to the backup, and an operator reset keeps it there until the converter is
// mended.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bench/simulated_saw.hpp"
#include "supervisor_fixture.hpp"

namespace saw::test {
namespace {

// --- ADC read failures: a composition root whose converters can fail --------------------

// A converter in front of the simulated board's that can fail its reads (a conversion
// timeout): the value it returns is the real one, so the failure is all there is to see.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor): final, only ever destroyed as itself
class FailingConverter final : public hal::AnalogInput {
 public:
  explicit FailingConverter(hal::AnalogInput& real) : real_(real) {}
  void fail(bool failing) { failing_ = failing; }

 private:
  hal::Result<hal::Counts> do_read() override {
    const hal::Result<hal::Counts> r = real_.read();
    return {r.value, failing_ ? hal::Status::timeout : r.status};
  }

  hal::AnalogInput& real_;
  bool failing_ = false;
};

// The host composition root of bench::SimulatedSaw, with the three converters behind
// FailingConverter: the firmware on the simulated board, in 1 ms steps, the background
// after each.
class SawWithFailingConverters {
 public:
  SawWithFailingConverters()
      : board_(saw::test::paper_scenario()),
        converters_{FailingConverter(board_.saw_current()), FailingConverter(board_.tachometer()),
                    FailingConverter(board_.armature_current())},
        firmware_(io(), bench::sim_scaling(), log_) {}

  void boot() {
    ASSERT_EQ(firmware_.start(), hal::Status::ok);
    run_for_ms(100);
  }
  void run_for_ms(int n) {
    for (int i = 0; i < n; ++i) {
      board_.advance(hal::Duration::milliseconds(1));
      firmware_.background();
      for (const std::uint8_t byte : board_.operator_link().take_output()) {
        if (byte != '\n') {
          partial_.push_back(static_cast<char>(byte));
        } else {
          if (partial_.rfind("T ", 0) != 0) {
            replies_.push_back(partial_);
          }
          partial_.clear();
        }
      }
    }
  }
  std::string command(const std::string& line) {
    std::vector<std::uint8_t> bytes(line.begin(), line.end());
    bytes.push_back('\n');
    board_.operator_link().inject(bytes);
    for (int i = 0; i < 500 && replies_.empty(); ++i) {
      run_for_ms(1);
    }
    if (replies_.empty()) {
      return "(no reply)";
    }
    std::string reply = replies_.front();
    replies_.erase(replies_.begin());
    return reply;
  }
  FailingConverter& converter(int channel) { return converters_[channel]; }
  const firmware::FastStatus& status() const { return firmware_.status(); }
  bool computer_selected() const { return board_.plant_commands().computer_selected; }
  double speed_rpm() { return board_.plant().truth().speed_rpm; }

 private:
  firmware::Io io() {
    auto& b = board_;
    return {converters_[0],        converters_[1],    converters_[2],
            b.drive_reference(),   b.drive_forward(), b.drive_reverse(),
            b.computer_select(),   b.alarm(),         b.emergency_stop(),
            b.drive_ready(),       b.at_loading(),    b.at_entry(),
            b.log_face_at_blade(), b.tail_at_blade(), b.forward_limit(),
            b.reverse_limit(),     b.clock(),         b.speed_loop_timer(),
            b.load_loop_timer(),   b.operator_link(), b.watchdog(),
            b.parameter_store()};
  }

  board::sim::SimBoard board_;
  FailingConverter converters_[3];
  firmware::ProductionLog log_;
  firmware::Firmware firmware_;
  std::string partial_;
  std::vector<std::string> replies_;
};

class AConverterThatFailsItsReads : public testing::TestWithParam<int> {};

TEST_P(AConverterThatFailsItsReads, HandsOverToTheBackupAndAResetKeepsItUntilMended) {
  SawWithFailingConverters saw;
  saw.boot();
  ASSERT_EQ(saw.command("COMPUTER"), "OK");
  ASSERT_EQ(saw.command("LOADED"), "OK");
  ASSERT_EQ(saw.command("START"), "OK");
  for (int i = 0; i < 5000 && saw.speed_rpm() < 100.0; ++i) {
    saw.run_for_ms(1);
  }
  ASSERT_EQ(saw.status().state, CycleState::approach);
  ASSERT_EQ(saw.status().faults, 0U);
  saw.converter(GetParam()).fail(true);
  int took = 0;
  while (saw.computer_selected() && took < 500) {
    saw.run_for_ms(1);
    ++took;
  }
  EXPECT_LE(took, firmware::info(Fault::saw_current_sensor).latency_periods * kPeriodMs);
  EXPECT_EQ(saw.status().faults, firmware::bit(Fault::saw_current_sensor));
  saw.run_for_ms(50);
  EXPECT_EQ(saw.status().state, CycleState::backup);
  // The converter still fails at rest: the cause is present, the reset keeps it.
  EXPECT_EQ(saw.command("RESET"), "ERR 11 faults remain: saw_current_sensor");
  saw.converter(GetParam()).fail(false);
  saw.run_for_ms(20);
  EXPECT_EQ(saw.command("RESET"), "OK");
  EXPECT_EQ(saw.status().faults, 0U);
}

std::string channel_name(const testing::TestParamInfo<int>& param_info) {
  switch (param_info.param) {
    case 0:
      return "saw_current";
    case 1:
      return "tachometer";
    default:
      return "armature_current";
  }
}

INSTANTIATE_TEST_SUITE_P(Channels, AConverterThatFailsItsReads, testing::Values(0, 1, 2),
                         channel_name);

}  // namespace
}  // namespace saw::test

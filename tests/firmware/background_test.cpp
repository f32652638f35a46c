// The background context's parts, each alone: the link's transmitter, the relay of cycle
// commands to the 5 ms loop, the parameters with their store and tuner builds, and the
// listings. A fixed-capacity fake port and a hand-moved clock; the simulated board's
// parameter store.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "board/sim/sim_parameter_store.hpp"
#include "firmware/command_relay.hpp"
#include "firmware/faults.hpp"
#include "firmware/link_transmitter.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/parameters.hpp"
#include "firmware/reports.hpp"

namespace {

using firmware::CycleCommand;
using firmware::CycleState;
using firmware::LinkTransmitter;

// A port that takes at most `per_write` bytes a call, as a UART's ring would.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor): final, only ever destroyed as itself
class SlowPort final : public hal::SerialPort {
 public:
  explicit SlowPort(std::size_t per_write) : per_write_(per_write) {}
  std::string sent;

 private:
  std::size_t do_write(const std::uint8_t* data, std::size_t size) override {
    const std::size_t n = size < per_write_ ? size : per_write_;
    sent.append(data, data + n);
    return n;
  }
  std::size_t do_read(std::uint8_t* /*buffer*/, std::size_t /*capacity*/) override { return 0; }
  std::size_t per_write_;
};

// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor): final, only ever destroyed as itself
class HandClock final : public hal::Clock {
 public:
  std::int64_t now_us = 0;

 private:
  hal::Instant do_now() override {
    return hal::Instant::from_boot(hal::Duration::microseconds(now_us));
  }
};

// Everything the transmitter has sent, flushed through a port that takes it all.
std::vector<std::string> lines(LinkTransmitter& tx) {
  SlowPort port(100000);
  tx.flush(port);
  std::vector<std::string> out;
  std::string line;
  for (const char c : port.sent) {
    if (c == '\n') {
      out.push_back(line);
      line.clear();
    } else {
      line.push_back(c);
    }
  }
  return out;
}

TEST(LinkTransmitter, SendsRepliesAsLines) {
  LinkTransmitter tx;
  tx.ok("");
  tx.ok("pong");
  tx.error(firmware::ErrorCode::wrong_state, "not allowed in this state");
  EXPECT_EQ(lines(tx),
            (std::vector<std::string>{"OK", "OK pong", "ERR 5 not allowed in this state"}));
}

TEST(LinkTransmitter, DrainsAsThePortTakesIt) {
  LinkTransmitter tx;
  tx.ok("a longer reply");
  SlowPort port(4);
  for (int i = 0; i < 3; ++i) {
    tx.flush(port);
  }
  EXPECT_EQ(port.sent, "OK a longer ");
  for (int i = 0; i < 10; ++i) {
    tx.flush(port);
  }
  EXPECT_EQ(port.sent, "OK a longer reply\n") << "nothing lost or repeated";
}

TEST(LinkTransmitter, DropsAWholeLineThatDoesNotFitAndCountsIt) {
  LinkTransmitter tx;
  const std::string line(LinkTransmitter::kMaxLineBytes - 3, 'x');
  int sent = 0;
  while (tx.has_room_for_a_line()) {
    tx.ok(line.c_str());
    ++sent;
  }
  EXPECT_EQ(tx.dropped_lines(), 0U);
  for (int i = 0; i < 20; ++i) {
    tx.ok(line.c_str());
  }
  EXPECT_GT(tx.dropped_lines(), 0U);
  for (const std::string& l : lines(tx)) {
    ASSERT_EQ(l, "OK " + line) << "no line is ever cut";
  }
}

class Relay : public testing::Test {
 protected:
  firmware::Mailboxes boxes_;
  firmware::CommandRelay relay_{boxes_.commands.producer(), boxes_.replies.consumer()};
  firmware::Queue<firmware::CommandRequest, 8>::Consumer loop_requests_ =
      boxes_.commands.consumer();
  firmware::Queue<firmware::CommandReply, 8>::Producer loop_replies_ = boxes_.replies.producer();
  LinkTransmitter tx_;
  HandClock clock_;
};

TEST_F(Relay, ForwardsACommandAndRepliesWithTheLoopsAnswer) {
  relay_.forward(CycleCommand::start, {}, clock_, tx_);
  EXPECT_TRUE(relay_.waiting());
  firmware::CommandRequest request{};
  ASSERT_TRUE(loop_requests_.pop(request));
  EXPECT_EQ(request.command, CycleCommand::start);
  loop_replies_.push({request.id, firmware::CommandResult::log_not_loaded, 0});
  relay_.answer(tx_);
  EXPECT_FALSE(relay_.waiting());
  EXPECT_EQ(lines(tx_), (std::vector<std::string>{"ERR 12 no log loaded: LOADED first"}));
}

TEST_F(Relay, NamesTheFaultsAResetLeaves) {
  relay_.forward(CycleCommand::reset, {}, clock_, tx_);
  firmware::CommandRequest request{};
  ASSERT_TRUE(loop_requests_.pop(request));
  loop_replies_.push(
      {request.id, firmware::CommandResult::accepted,
       firmware::bit(firmware::Fault::tachometer) | firmware::bit(firmware::Fault::travel_limit)});
  relay_.answer(tx_);
  EXPECT_EQ(lines(tx_),
            (std::vector<std::string>{"ERR 11 faults remain: tachometer travel_limit"}));
}

TEST_F(Relay, ReportsAnUnansweredCommandAndIgnoresItsLateAnswer) {
  clock_.now_us = 1000;
  relay_.forward(CycleCommand::hold, {}, clock_, tx_);
  firmware::CommandRequest request{};
  ASSERT_TRUE(loop_requests_.pop(request));
  relay_.check_timeout(101000, tx_);
  EXPECT_TRUE(relay_.waiting()) << "100 ms is not yet late";
  relay_.check_timeout(101001, tx_);
  EXPECT_FALSE(relay_.waiting());
  loop_replies_.push({request.id, firmware::CommandResult::accepted, 0});
  relay_.answer(tx_);
  EXPECT_EQ(lines(tx_), (std::vector<std::string>{"ERR 10 no answer from the control loop"}));
}

TEST_F(Relay, AFullQueueIsBusy) {
  for (int i = 0; i < 8; ++i) {
    relay_.forward(CycleCommand::stop, {}, clock_, tx_);
  }
  EXPECT_TRUE(lines(tx_).empty());
  relay_.forward(CycleCommand::stop, {}, clock_, tx_);
  EXPECT_EQ(lines(tx_), (std::vector<std::string>{"ERR 10 busy"}));
}

class ParametersTest : public testing::Test {
 protected:
  std::string set(const std::string& name, const std::string& value) {
    parameters_.set(name.data(), name.size(), value.data(), value.size(), tx_);
    return lines(tx_).back();
  }
  std::string get(const std::string& name) {
    parameters_.get(name.data(), name.size(), tx_);
    return lines(tx_).back();
  }
  const firmware::Config& published() { return boxes_.config.reader().view().config; }

  board::sim::SimParameterStore store_;
  firmware::Mailboxes boxes_;
  firmware::Parameters parameters_{store_,
                                   {.config = boxes_.config.writer(),
                                    .tuners = boxes_.tuners.builder(),
                                    .store_writes = boxes_.store_writes.writer()}};
  LinkTransmitter tx_;
};

TEST_F(ParametersTest, StartOnAnEmptyStoreIsTheDefaultsWithoutComplaint) {
  EXPECT_EQ(parameters_.start(), 0U);
  EXPECT_EQ(parameters_.boot_outcome(), firmware::StoreOutcome::empty);
  EXPECT_EQ(boxes_.config.reader().sequence(), 1U) << "published once";
  EXPECT_TRUE(boxes_.tuners.user().active().configured());
}

TEST_F(ParametersTest, ACorruptStoreBootsOnTheDefaultsAndSaysSo) {
  store_.image()[20] = 0x00;  // not erased, not a record
  EXPECT_EQ(parameters_.start(), firmware::bit(firmware::Fault::parameters_defaulted));
}

TEST_F(ParametersTest, SetValidatesPublishesAndAnswers) {
  parameters_.start();
  EXPECT_EQ(set("current_setpoint_a", "15.5"), "OK current_setpoint_a=15.5");
  EXPECT_EQ(published().current_setpoint_a, 15.5F);
  EXPECT_EQ(set("current_setpoint_a", "61"), "ERR 3 out of range: current_setpoint_a in [1, 60]");
  EXPECT_EQ(set("entry_samples", "8.5"), "ERR 3 not a whole number: entry_samples in [1, 64]");
  EXPECT_EQ(set("entry_samples", "12"), "OK entry_samples=12");
  EXPECT_EQ(published().entry_samples, 12U);
  EXPECT_EQ(set("monitor_only", "0.5"), "ERR 3 not a whole number: monitor_only in [0, 1]");
  EXPECT_EQ(set("min_cut_feed_m_min", "39"), "OK min_cut_feed_m_min=39");
  EXPECT_EQ(set("max_cut_feed_m_min", "30"), "ERR 13 inconsistent with the other feeds");
  EXPECT_EQ(set("kj_min_a_per_rpm", "0.04"),
            "ERR 13 inconsistent with kj_min < kj_initial < kj_max");
  EXPECT_EQ(set("nonsense", "1"), "ERR 8 unknown parameter");
  EXPECT_EQ(set("control_weight", "1e"), "ERR 2 bad number");
  EXPECT_EQ(get("entry_samples"), "OK entry_samples=12 -");
  EXPECT_EQ(published().current_setpoint_a, 15.5F) << "nothing refused reached the loops";
}

TEST_F(ParametersTest, ARetuneBuildsTheSpareAndOnlyAGoodOneSwapsIn) {
  parameters_.start();
  control::SelfTuner<float>* before = &boxes_.tuners.user().active();
  EXPECT_EQ(set("control_weight", "0.5"), "OK control_weight=0.5");
  control::SelfTuner<float>* after = &boxes_.tuners.user().active();
  EXPECT_NE(before, after) << "the spare, built, is the one in use";
  EXPECT_FLOAT_EQ(after->config().control_weight, 0.5F);
  EXPECT_EQ(set("control_weight", "0.5"), "OK control_weight=0.5");
  EXPECT_EQ(&boxes_.tuners.user().active(), after) << "the same value needs no rebuild";
}

TEST_F(ParametersTest, TheTunerTakesTheIdentifiedLagsOnceTheyMove) {
  parameters_.start();
  const firmware::Config nominal;
  control::SelfTuner<float>* before = &boxes_.tuners.user().active();
  // What the 40 ms loop reports before any fit: the nominal values, no rebuild.
  parameters_.adopt_lags(nominal.load_time_constant_s, nominal.speed_loop_time_constant_s);
  EXPECT_EQ(&boxes_.tuners.user().active(), before);
  // A fit 1 % off is no change worth a rebuild; 20 % is.
  parameters_.adopt_lags(nominal.load_time_constant_s * 1.01F, nominal.speed_loop_time_constant_s);
  EXPECT_EQ(&boxes_.tuners.user().active(), before);
  parameters_.adopt_lags(0.12F, 0.025F);
  control::SelfTuner<float>& after = boxes_.tuners.user().active();
  ASSERT_NE(&after, before);
  EXPECT_FLOAT_EQ(after.config().load_time_constant_s, 0.12F);
  EXPECT_FLOAT_EQ(after.config().speed_loop_time_constant_s, 0.025F);
  // A retune the operator makes keeps the identified lags.
  EXPECT_EQ(set("control_weight", "0.5"), "OK control_weight=0.5");
  EXPECT_FLOAT_EQ(boxes_.tuners.user().active().config().load_time_constant_s, 0.12F);
  // With identification off the configured lags are back in the table.
  EXPECT_EQ(set("identify_lags", "0"), "OK identify_lags=0");
  EXPECT_FLOAT_EQ(boxes_.tuners.user().active().config().load_time_constant_s,
                  nominal.load_time_constant_s);
  parameters_.adopt_lags(0.2F, 0.04F);
  EXPECT_FLOAT_EQ(boxes_.tuners.user().active().config().load_time_constant_s,
                  nominal.load_time_constant_s);
}

TEST_F(ParametersTest, SavesOnlyAtRestAndMarksTheSave) {
  parameters_.start();
  parameters_.save(CycleState::cut, tx_);
  EXPECT_EQ(lines(tx_).back(), "ERR 5 save only with the carriage at rest");
  EXPECT_EQ(boxes_.store_writes.reader().load(), 0U);
  parameters_.save(CycleState::idle, tx_);
  EXPECT_EQ(lines(tx_).back(), "OK saved sequence=1");
  EXPECT_EQ(boxes_.store_writes.reader().load(), 2U) << "odd during the save, even after";
  store_.cut_power_after(0);
  parameters_.save(CycleState::stopped, tx_);
  EXPECT_EQ(lines(tx_).back(), "ERR 9 parameter store write failed; the previous copy is kept");
}

TEST_F(ParametersTest, DefaultsRestoreAndPublishTheDefaults) {
  parameters_.start();
  set("current_setpoint_a", "12");
  parameters_.defaults(tx_);
  EXPECT_EQ(lines(tx_).back(), "OK defaults");
  EXPECT_EQ(published().current_setpoint_a, firmware::Config{}.current_setpoint_a);
}

TEST(Listing, GoesOutAsTheBufferDrains) {
  LinkTransmitter tx;
  firmware::Listing listing;
  firmware::ProductionLog log;
  const firmware::Config config;
  listing.start_parameters(tx);
  EXPECT_TRUE(listing.busy());
  std::vector<std::string> got;
  for (int pass = 0; pass < 100 && listing.busy(); ++pass) {
    listing.continue_listing(config, log, tx);
    for (const std::string& l : lines(tx)) {
      got.push_back(l);
    }
  }
  EXPECT_FALSE(listing.busy());
  ASSERT_EQ(got.size(), firmware::kParameterCount + 1U);
  EXPECT_EQ(got.front(), "OK count=" + std::to_string(firmware::kParameterCount));
  EXPECT_EQ(got[1], "OK current_setpoint_a=17.9 A [1, 60]");
  EXPECT_EQ(tx.dropped_lines(), 0U);
}

}  // namespace

// Clock, timers, serial link and watchdog of the simulated board.
#include <gtest/gtest.h>

#include <vector>

#include "board/sim/sim_board.hpp"
#include "sim_board_fixture.hpp"

namespace {

using board::sim::SimBoard;
using hal::Duration;

struct Recorder {
  std::vector<std::pair<char, std::int64_t>> calls;
  SimBoard* board = nullptr;
};

void on_fast(void* context) {
  auto* r = static_cast<Recorder*>(context);
  r->calls.emplace_back('F', r->board->now().since_boot().count_us());
}

void on_slow(void* context) {
  auto* r = static_cast<Recorder*>(context);
  r->calls.emplace_back('S', r->board->now().since_boot().count_us());
}

TEST(SimTimers, FireOnTheirPeriodsTheFastOneFirst) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  Recorder r;
  r.board = &b;
  ASSERT_EQ(b.speed_loop_timer().start(board::sim::kSpeedLoopPeriod, {on_fast, &r}),
            hal::Status::ok);
  ASSERT_EQ(b.load_loop_timer().start(board::sim::kLoadLoopPeriod, {on_slow, &r}), hal::Status::ok);
  b.advance(Duration::seconds(1));
  EXPECT_EQ(b.speed_loop_timer().fired(), 200U);
  EXPECT_EQ(b.load_loop_timer().fired(), 25U);
  ASSERT_GE(r.calls.size(), 9U);
  for (int i = 0; i < 8; ++i) {  // F at 5, 10, ... 40 ms, then S at 40 ms
    EXPECT_EQ(r.calls[static_cast<std::size_t>(i)].first, 'F');
    EXPECT_EQ(r.calls[static_cast<std::size_t>(i)].second, 5000 * (i + 1));
  }
  EXPECT_EQ(r.calls[8].first, 'S');
  EXPECT_EQ(r.calls[8].second, 40000);
  b.load_loop_timer().stop();
  b.advance(Duration::milliseconds(100));
  EXPECT_EQ(b.load_loop_timer().fired(), 25U);
  EXPECT_EQ(b.speed_loop_timer().fired(), 220U);
}

TEST(SimTimers, RefuseAPeriodThatIsNotWholePlantSteps) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  EXPECT_EQ(b.speed_loop_timer().start(Duration::microseconds(150), {}), hal::Status::out_of_range);
  EXPECT_EQ(b.speed_loop_timer().start(Duration{}, {}), hal::Status::out_of_range);
  EXPECT_FALSE(b.speed_loop_timer().running());
}

TEST(SimClock, AdvancesOnlyWithTheBoard) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  EXPECT_EQ(b.clock().now().since_boot(), Duration{});
  b.advance(Duration::milliseconds(12));
  EXPECT_EQ(b.clock().now().since_boot(), Duration::milliseconds(12));
  EXPECT_EQ(m.steps, 24U) << "one machine step per 0.5 ms";
}

TEST(SimSerialPort, IsAByteQueueEachWay) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  hal::SerialPort& port = b.operator_link();
  EXPECT_EQ(b.operator_link().inject({'S', 'E', 'T', '\n'}), 4U);
  std::uint8_t buffer[16] = {};
  EXPECT_EQ(port.read(buffer, 2), 2U);
  EXPECT_EQ(buffer[0], 'S');
  EXPECT_EQ(port.read(buffer, 16), 2U);
  EXPECT_EQ(buffer[1], '\n');
  EXPECT_EQ(port.read(buffer, 16), 0U);
  const std::uint8_t reply[] = {'O', 'K'};
  EXPECT_EQ(port.write(reply, 2), 2U);
  EXPECT_EQ(b.operator_link().take_output(), (std::vector<std::uint8_t>{'O', 'K'}));
  EXPECT_TRUE(b.operator_link().take_output().empty());
}

TEST(SimSerialPort, FixedCapacityIsReportedNotExceeded) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  std::vector<std::uint8_t> big(board::sim::kSerialQueueBytes + 10, 0x55);
  EXPECT_EQ(b.operator_link().inject(big), board::sim::kSerialQueueBytes);
  hal::SerialPort& port = b.operator_link();
  EXPECT_EQ(port.write(big.data(), big.size()), board::sim::kSerialQueueBytes);
  EXPECT_EQ(b.operator_link().overflowed_bytes(), 10U);
}

TEST(SimWatchdog, ReportsAMissedServiceOnce) {
  saw::test::FakeMachine m;
  SimBoard b(m);
  hal::Watchdog& dog = b.watchdog();
  EXPECT_EQ(dog.start(Duration{}), hal::Status::out_of_range);
  ASSERT_EQ(dog.start(Duration::milliseconds(50)), hal::Status::ok);
  for (int i = 0; i < 100; ++i) {
    b.advance(Duration::milliseconds(10));
    dog.service();
  }
  EXPECT_EQ(b.watchdog().missed_services(), 0U);
  b.advance(Duration::milliseconds(50));
  EXPECT_EQ(b.watchdog().missed_services(), 0U);  // exactly on time is not late
  b.advance(Duration::milliseconds(200));
  EXPECT_EQ(b.watchdog().missed_services(), 1U);
  EXPECT_EQ(b.watchdog().first_miss().since_boot(),
            Duration::microseconds(1050500));  // the first plant step past 1.05 s
  dog.service();
  b.advance(Duration::milliseconds(60));
  EXPECT_EQ(b.watchdog().missed_services(), 2U);
}

}  // namespace

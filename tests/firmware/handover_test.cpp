// The hand-over primitives, through their writer and reader ends, with preemption acted
// out at the worst moments.
#include "firmware/handover.hpp"

#include <gtest/gtest.h>

#include <random>
#include <type_traits>

namespace {

struct Record {
  std::uint32_t a;
  std::uint32_t b;
  std::uint32_t c;
};

Record consistent(std::uint32_t n) {
  return {n, n * 3U, n * 7U};
}
bool is_consistent(const Record& r) {
  return r.b == r.a * 3U && r.c == r.a * 7U;
}

TEST(SeqLock, AWriteDuringTheCopyIsDetectedAndRetried) {
  firmware::SeqLock<Record> lock;
  auto writer = lock.writer();
  const auto reader = lock.reader();
  writer.write(consistent(1));
  int preemptions = 0;
  std::uint32_t n = 1;
  Record out{};
  std::uint32_t sequence = 0;
  // The 5 ms writer preempts the 40 ms reader in the middle of its first copy.
  const bool ok = reader.read(out, sequence, [&] {
    if (preemptions++ == 0) {
      writer.write(consistent(++n));
    }
  });
  EXPECT_TRUE(ok);
  EXPECT_TRUE(is_consistent(out));
  EXPECT_EQ(out.a, 2U);  // the retry got the newer record
  EXPECT_EQ(preemptions, 2);
}

TEST(SeqLock, AWriterThatNeverStopsIsReportedNotWaitedFor) {
  firmware::SeqLock<Record> lock;
  auto writer = lock.writer();
  std::uint32_t n = 0;
  Record out{};
  std::uint32_t sequence = 0;
  EXPECT_FALSE(lock.reader().read(out, sequence, [&] { writer.write(consistent(++n)); }));
  EXPECT_EQ(n, static_cast<std::uint32_t>(firmware::SeqLock<Record>::kMaxAttempts));
}

TEST(DoubleBuffer, ReaderAlwaysSeesAWholeRecord) {
  // The writer (lower priority) is interrupted by the reader at random points of a
  // publish; the reader can only ever see the other, complete slot.
  firmware::DoubleBuffer<Record> box;
  auto writer = box.writer();
  const auto reader = box.reader();
  writer.publish(consistent(0));
  std::mt19937 rng(9);
  for (std::uint32_t n = 1; n < 10000; ++n) {
    if (rng() % 3U == 0U) {
      const Record seen = reader.read();
      ASSERT_TRUE(is_consistent(seen));
      ASSERT_LE(seen.a, n - 1U);
    }
    writer.publish(consistent(n));
    ASSERT_EQ(reader.read().a, n);
    ASSERT_EQ(reader.view().a, n);
  }
  EXPECT_EQ(reader.sequence(), 10000U);
}

TEST(DoubleBuffer, FreshSaysOncePerPublication) {
  firmware::DoubleBuffer<Record> box;
  const auto reader = box.reader();
  std::uint32_t seen = reader.sequence();
  EXPECT_FALSE(reader.fresh(seen));
  box.writer().publish(consistent(1));
  EXPECT_TRUE(reader.fresh(seen));
  EXPECT_FALSE(reader.fresh(seen));
}

TEST(Queue, KeepsOrderAndCountsWhatFoundItFull) {
  firmware::Queue<std::uint32_t, 4> q;
  auto producer = q.producer();
  auto consumer = q.consumer();
  for (std::uint32_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(producer.push(i));
  }
  EXPECT_FALSE(producer.push(99));
  EXPECT_EQ(consumer.dropped(), 1U);
  std::uint32_t v = 0;
  for (std::uint32_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(consumer.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(consumer.pop(v));
  // Wrapping indices over many cycles.
  for (std::uint32_t i = 0; i < 100000; ++i) {
    ASSERT_TRUE(producer.push(i));
    ASSERT_TRUE(consumer.pop(v));
    ASSERT_EQ(v, i);
  }
  EXPECT_TRUE(consumer.empty());
}

TEST(Signal, CarriesTheLatestWordAndCounts) {
  firmware::Signal<std::uint32_t> saves;
  auto writer = saves.writer();
  const auto reader = saves.reader();
  EXPECT_EQ(reader.load(), 0U);
  EXPECT_EQ(writer.increment(), 1U);
  EXPECT_EQ(writer.increment(), 2U);
  writer.store(7U);
  EXPECT_EQ(reader.load(), 7U);
}

// An end is all a context gets: a reader cannot write and a writer cannot read.
template <typename End>
concept can_publish = requires(End e, const Record& r) {
  e.publish(r);
};
template <typename End>
concept can_read = requires(End e) {
  e.read();
};
static_assert(can_publish<firmware::DoubleBuffer<Record>::Writer>);
static_assert(!can_publish<firmware::DoubleBuffer<Record>::Reader>);
static_assert(can_read<firmware::DoubleBuffer<Record>::Reader>);
static_assert(!can_read<firmware::DoubleBuffer<Record>::Writer>);
static_assert(!can_publish<firmware::DoubleBuffer<Record>>, "the box itself has no writes");
static_assert(!can_read<firmware::DoubleBuffer<Record>>, "and no reads");

}  // namespace

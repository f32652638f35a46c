// The hand-over primitives, with preemption acted out at the worst moments.
#include "firmware/handover.hpp"

#include <gtest/gtest.h>

#include <random>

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
  lock.write(consistent(1));
  int preemptions = 0;
  std::uint32_t n = 1;
  Record out{};
  std::uint32_t sequence = 0;
  // The 5 ms writer preempts the 40 ms reader in the middle of its first copy.
  const bool ok = lock.read(out, sequence, [&] {
    if (preemptions++ == 0) {
      lock.write(consistent(++n));
    }
  });
  EXPECT_TRUE(ok);
  EXPECT_TRUE(is_consistent(out));
  EXPECT_EQ(out.a, 2U);  // the retry got the newer record
  EXPECT_EQ(preemptions, 2);
}

TEST(SeqLock, AWriterThatNeverStopsIsReportedNotWaitedFor) {
  firmware::SeqLock<Record> lock;
  std::uint32_t n = 0;
  Record out{};
  std::uint32_t sequence = 0;
  EXPECT_FALSE(lock.read(out, sequence, [&] { lock.write(consistent(++n)); }));
  EXPECT_EQ(n, static_cast<std::uint32_t>(firmware::SeqLock<Record>::kMaxAttempts));
}

TEST(DoubleBuffer, ReaderAlwaysSeesAWholeRecord) {
  // The writer (lower priority) is interrupted by the reader at random points of a
  // publish; the reader can only ever see the other, complete slot.
  firmware::DoubleBuffer<Record> box;
  box.publish(consistent(0));
  std::mt19937 rng(9);
  for (std::uint32_t n = 1; n < 10000; ++n) {
    if (rng() % 3U == 0U) {
      const Record seen = box.read();
      ASSERT_TRUE(is_consistent(seen));
      ASSERT_LE(seen.a, n - 1U);
    }
    box.publish(consistent(n));
    ASSERT_EQ(box.read().a, n);
  }
  EXPECT_EQ(box.sequence(), 10000U);
}

TEST(SpscQueue, KeepsOrderAndReportsOverflow) {
  firmware::SpscQueue<std::uint32_t, 4> q;
  for (std::uint32_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(q.push(i));
  }
  EXPECT_FALSE(q.push(99));
  EXPECT_EQ(q.dropped(), 1U);
  std::uint32_t v = 0;
  for (std::uint32_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.pop(v));
  // Wrapping indices over many cycles.
  for (std::uint32_t i = 0; i < 100000; ++i) {
    ASSERT_TRUE(q.push(i));
    ASSERT_TRUE(q.pop(v));
    ASSERT_EQ(v, i);
  }
  EXPECT_TRUE(q.empty());
}

}  // namespace

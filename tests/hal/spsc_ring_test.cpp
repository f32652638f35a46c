// The project's one ring (hal/spsc_ring.hpp): order, the full and empty ends, the bulk
// calls' partial transfers, and many wraps of the masked index.
#include "hal/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

TEST(SpscRing, KeepsOrderAndRefusesWhenFull) {
  hal::SpscRing<std::uint32_t, 4> ring;
  EXPECT_TRUE(ring.empty());
  for (std::uint32_t i = 1; i <= 4; ++i) {
    EXPECT_TRUE(ring.push(i));
  }
  EXPECT_FALSE(ring.push(5)) << "a full ring takes nothing more";
  EXPECT_EQ(ring.size(), 4U);
  std::uint32_t out = 0;
  for (std::uint32_t i = 1; i <= 4; ++i) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out, i);
  }
  out = 99;
  EXPECT_FALSE(ring.pop(out));
  EXPECT_EQ(out, 99U) << "an empty ring leaves the output alone";
}

TEST(SpscRing, BulkCallsMoveWhatFitsAndWhatIsThere) {
  hal::SpscRing<std::uint8_t, 8> ring;
  const std::uint8_t data[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  EXPECT_EQ(ring.push(data, 12), 8U);
  std::uint8_t out[16] = {};
  EXPECT_EQ(ring.pop(out, 3), 3U);
  EXPECT_EQ(ring.push(data + 8, 4), 3U) << "three places came free";
  EXPECT_EQ(ring.pop(out + 3, 16), 8U);
  const std::vector<std::uint8_t> got(out, out + 11);
  EXPECT_EQ(got, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
}

TEST(SpscRing, WrapsItsIndicesManyTimes) {
  hal::SpscRing<std::uint16_t, 4> ring;
  std::uint16_t next_in = 0;
  std::uint16_t next_out = 0;
  for (int round = 0; round < 10000; ++round) {
    const int n = 1 + round % 4;
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(ring.push(next_in++));
    }
    for (int i = 0; i < n; ++i) {
      std::uint16_t v = 0;
      ASSERT_TRUE(ring.pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
  EXPECT_TRUE(ring.empty());
}

static_assert(hal::SpscRing<char, 64>::capacity() == 64);

}  // namespace

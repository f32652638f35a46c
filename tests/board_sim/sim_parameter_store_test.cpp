// The parameter store fake: flash semantics, and power cut at a chosen byte.
#include "board/sim/sim_parameter_store.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numeric>

namespace {

using board::sim::SimParameterStore;
using hal::Status;

std::array<std::uint8_t, 100> pattern() {
  std::array<std::uint8_t, 100> a{};
  std::iota(a.begin(), a.end(), std::uint8_t{1});
  return a;
}

TEST(SimParameterStore, BehavesLikeNorFlash) {
  SimParameterStore store;
  hal::ParameterStore& s = store;
  EXPECT_EQ(s.sector_count(), 2U);
  EXPECT_EQ(s.sector_size(), 1024U);
  std::array<std::uint8_t, 4> read{};
  ASSERT_EQ(s.read(0, read.data(), read.size()), Status::ok);
  EXPECT_EQ(read, (std::array<std::uint8_t, 4>{0xFF, 0xFF, 0xFF, 0xFF}));  // erased
  const std::uint8_t first[] = {0xF0, 0x0F};
  const std::uint8_t second[] = {0x3C, 0xFF};
  ASSERT_EQ(s.program(10, first, 2), Status::ok);
  ASSERT_EQ(s.program(10, second, 2), Status::ok);  // only clears bits
  ASSERT_EQ(s.read(10, read.data(), 2), Status::ok);
  EXPECT_EQ(read[0], 0x30);
  EXPECT_EQ(read[1], 0x0F);
  ASSERT_EQ(s.erase_sector(0), Status::ok);
  ASSERT_EQ(s.read(10, read.data(), 2), Status::ok);
  EXPECT_EQ(read[0], 0xFF);
  EXPECT_EQ(s.erase_sector(2), Status::out_of_range);
  EXPECT_EQ(s.read(2047, read.data(), 2), Status::out_of_range);
  EXPECT_EQ(s.program(2047, first, 2), Status::out_of_range);
}

TEST(SimParameterStore, PowerCutStopsAProgramAtTheChosenByte) {
  for (std::size_t cut : {0U, 1U, 37U, 99U}) {
    SimParameterStore store;
    hal::ParameterStore& s = store;
    const auto data = pattern();
    store.cut_power_after(cut);
    EXPECT_EQ(s.program(100, data.data(), data.size()), Status::power_lost) << cut;
    EXPECT_FALSE(store.powered());
    for (std::size_t i = 0; i < data.size(); ++i) {
      const std::uint8_t want = i < cut ? data[i] : 0xFF;
      ASSERT_EQ(store.image()[100 + i], want) << "cut " << cut << ", byte " << i;
    }
    std::uint8_t byte = 0;
    EXPECT_EQ(s.read(0, &byte, 1), Status::power_lost);  // dead until power returns
    EXPECT_EQ(s.erase_sector(0), Status::power_lost);
    store.restore_power();
    EXPECT_EQ(s.read(100, &byte, 1), Status::ok);
  }
  SimParameterStore whole;
  whole.cut_power_after(100);
  const auto data = pattern();
  hal::ParameterStore& s = whole;
  EXPECT_EQ(s.program(0, data.data(), data.size()), Status::ok);  // exactly enough
  EXPECT_TRUE(whole.powered());
}

TEST(SimParameterStore, PowerCutStopsAnEraseHalfWay) {
  SimParameterStore store;
  hal::ParameterStore& s = store;
  const std::array<std::uint8_t, 1024> zeros{};
  ASSERT_EQ(s.program(1024, zeros.data(), zeros.size()), Status::ok);
  store.cut_power_after(300);
  EXPECT_EQ(s.erase_sector(1), Status::power_lost);
  EXPECT_EQ(store.image()[1024 + 299], 0xFF);
  EXPECT_EQ(store.image()[1024 + 300], 0x00);
  EXPECT_EQ(store.sectors_erased(), 0U);
}

}  // namespace

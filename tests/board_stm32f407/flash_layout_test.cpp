// The parameter store's mapping onto flash sectors 1 and 2 of the STM32F407.
#include <gtest/gtest.h>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/flash_layout.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

TEST(Stm32f407Flash, SectorMapOfRm0090) {
  EXPECT_EQ(flash_sector_base(0U), 0x08000000U);
  EXPECT_EQ(flash_sector_base(1U), 0x08004000U);
  EXPECT_EQ(flash_sector_base(2U), 0x08008000U);
  EXPECT_EQ(flash_sector_base(4U), 0x08010000U);
  EXPECT_EQ(flash_sector_base(5U), 0x08020000U);
  EXPECT_EQ(flash_sector_base(11U), 0x080E0000U);
  EXPECT_EQ(flash_sector_base(11U) + flash_sector_bytes(11U), 0x08100000U);
  EXPECT_EQ(flash_sector_of(0x08000000U).value, 0U);
  EXPECT_EQ(flash_sector_of(0x08004000U).value, 1U);
  EXPECT_EQ(flash_sector_of(0x08007FFFU).value, 1U);
  EXPECT_EQ(flash_sector_of(0x08008000U).value, 2U);
  EXPECT_EQ(flash_sector_of(0x0800BFFFU).value, 2U);
  EXPECT_EQ(flash_sector_of(0x0800C000U).value, 3U);
  EXPECT_EQ(flash_sector_of(0x080FFFFFU).value, 11U);
  EXPECT_FALSE(flash_sector_of(0x08100000U).ok());
  EXPECT_FALSE(flash_sector_of(0x07FFFFFFU).ok());
}

TEST(Stm32f407Flash, StoreAddressesMapToSectorsOneAndTwo) {
  const StoreWindow& w = kParameterWindow;
  EXPECT_EQ(w.sectors, 2U);
  EXPECT_EQ(w.device_address(0, 1).value, 0x08004000U);
  EXPECT_EQ(flash_sector_of(w.device_address(0, 1).value).value, 1U);
  EXPECT_EQ(flash_sector_of(w.device_address(16383, 1).value).value, 1U);
  EXPECT_EQ(flash_sector_of(w.device_address(16384, 1).value).value, 2U);
  EXPECT_EQ(w.device_address(32767, 1).value, 0x0800BFFFU);
  EXPECT_EQ(w.device_sector(0).value, 1U);
  EXPECT_EQ(w.device_sector(1).value, 2U);
  // Store sector s starts at s x sector_size, as the firmware's ParameterStorage assumes.
  for (std::size_t s = 0; s < w.sectors; ++s) {
    EXPECT_EQ(w.device_address(s * w.sector_bytes(), 0).value,
              flash_sector_base(w.device_sector(s).value));
  }
}

TEST(Stm32f407Flash, OutOfRangeRefused) {
  const StoreWindow& w = kParameterWindow;
  EXPECT_TRUE(w.device_address(0, 32768).ok());
  EXPECT_TRUE(w.device_address(32768, 0).ok());
  EXPECT_FALSE(w.device_address(32768, 1).ok());
  EXPECT_FALSE(w.device_address(32767, 2).ok());
  EXPECT_FALSE(w.device_address(0, 32769).ok());
  EXPECT_FALSE(w.device_address(SIZE_MAX, 2).ok());  // no wrap-around
  EXPECT_FALSE(w.device_address(1, SIZE_MAX).ok());
  EXPECT_FALSE(w.device_sector(2).ok());
  EXPECT_FALSE(w.device_sector(SIZE_MAX).ok());
}

TEST(Stm32f407Flash, OverlapAndValidity) {
  // (The board's window against its image is a static_assert in board_checks.cpp.)
  const StoreWindow w{1U, 2U};
  EXPECT_TRUE(w.overlaps(0x0800BFFCU, 8U));        // the last word and the first of sector 3
  EXPECT_TRUE(w.overlaps(0x08003FFCU, 8U));        // the last of sector 0 and the first of 1
  EXPECT_FALSE(w.overlaps(0x0800C000U, 4U));       // just after
  EXPECT_FALSE(w.overlaps(0x08000000U, 0x4000U));  // just before
  // Sectors of unequal size, or beyond the chip, do not make a window.
  EXPECT_FALSE((StoreWindow{3U, 2U}.valid()));   // 16 KiB + 64 KiB
  EXPECT_FALSE((StoreWindow{11U, 2U}.valid()));  // sector 12 does not exist
  EXPECT_TRUE((StoreWindow{10U, 2U}.valid()));
  EXPECT_FALSE((StoreWindow{1U, 0U}.valid()));
}

TEST(Stm32f407Flash, WordMergeKeepsTheBytesOutsideTheRange) {
  const std::uint8_t data[] = {0x12U, 0x34U, 0x56U, 0x78U, 0x9AU};
  // A whole word, little-endian.
  EXPECT_EQ(flash_word_value(0x08004000U, 0x08004000U, 0x08004004U, data), 0x78563412U);
  // Two bytes from offset 1: 0xFF, which programs nothing, in lanes 0 and 3.
  EXPECT_EQ(flash_word_value(0x08004000U, 0x08004001U, 0x08004003U, data), 0xFF3412FFU);
  // A range from offset 3 over five bytes: the first word has one byte, the second four.
  EXPECT_EQ(flash_word_value(0x08004000U, 0x08004003U, 0x08004008U, data), 0x12FFFFFFU);
  EXPECT_EQ(flash_word_value(0x08004004U, 0x08004003U, 0x08004008U, data), 0x9A785634U);
  // A word outside the range is all 0xFF.
  EXPECT_EQ(flash_word_value(0x08004008U, 0x08004003U, 0x08004008U, data), 0xFFFFFFFFU);
  // Zero bytes in the data are programmed as zeros.
  const std::uint8_t zeros[] = {0U, 0U};
  EXPECT_EQ(flash_word_value(0x08004000U, 0x08004002U, 0x08004004U, zeros), 0x0000FFFFU);
}

TEST(Stm32f407Flash, ProgrammingOnlyClearsBits) {
  EXPECT_EQ(flash_programmed(0xFFFFFFFFU, 0x12345678U), 0x12345678U);
  EXPECT_EQ(flash_programmed(0xFFFF00FFU, 0x12345678U), 0x12340078U);  // a 0 stays 0
  EXPECT_EQ(flash_programmed(0x12345678U, 0xFFFFFFFFU), 0x12345678U);  // nothing to do
}

}  // namespace

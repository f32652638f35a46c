// CRC-32 of the parameter records (firmware/crc32.hpp): IEEE 802.3, reflected, as zlib and
// Ethernet compute it; known answers, and a CRC continued over parts.
#include "firmware/crc32.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string_view>
#include <vector>

namespace {

std::uint32_t crc_of(std::string_view s, std::uint32_t crc = 0) {
  const std::vector<std::uint8_t> bytes(s.begin(), s.end());
  return firmware::crc32(bytes.data(), bytes.size(), crc);
}

TEST(Crc32, GivesTheKnownAnswers) {
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926U) << "the check value of CRC-32/ISO-HDLC";
  EXPECT_EQ(crc_of(""), 0x00000000U);
  EXPECT_EQ(crc_of("a"), 0xE8B7BE43U);
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339U);
}

TEST(Crc32, ContinuesOverParts) {
  EXPECT_EQ(crc_of("6789", crc_of("12345")), crc_of("123456789"));
}

TEST(Crc32, SeesEveryBitFlip) {
  std::uint8_t record[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  const std::uint32_t good = firmware::crc32(record, sizeof(record));
  for (std::size_t byte = 0; byte < sizeof(record); ++byte) {
    for (unsigned bit = 0; bit < 8U; ++bit) {
      record[byte] = static_cast<std::uint8_t>(record[byte] ^ (1U << bit));
      EXPECT_NE(firmware::crc32(record, sizeof(record)), good) << byte << ":" << bit;
      record[byte] = static_cast<std::uint8_t>(record[byte] ^ (1U << bit));
    }
  }
}

// The table is built at compile time; so is a CRC.
constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(firmware::crc32(kCheck, sizeof(kCheck)) == 0xCBF43926U);

}  // namespace

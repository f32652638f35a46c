// The operator link's line assembler (firmware/line_assembler.hpp): lines, CR LF, an
// overlong line and binary bytes, each reported once and never handed on.
#include "firmware/line_assembler.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using firmware::LineAssembler;
using Event = LineAssembler::Event;

struct Seen {
  Event event;
  std::string line;
};

std::vector<Seen> feed(LineAssembler& a, const std::string& bytes) {
  std::vector<Seen> seen;
  for (const char c : bytes) {
    const Event e = a.feed(static_cast<std::uint8_t>(c));
    if (e != Event::none) {
      seen.push_back({e, e == Event::line ? std::string(a.line(), a.length()) : ""});
    }
  }
  return seen;
}

TEST(LineAssembler, HandsOnEachLineWithoutItsEnding) {
  LineAssembler a;
  const auto seen = feed(a, "PING\nSET x 1\r\n\n");
  ASSERT_EQ(seen.size(), 3U);
  EXPECT_EQ(seen[0].line, "PING");
  EXPECT_EQ(seen[1].line, "SET x 1") << "CR LF from terminal programs";
  EXPECT_EQ(seen[2].event, Event::line);
  EXPECT_EQ(seen[2].line, "") << "an empty line is a line; the dispatcher ignores it";
}

TEST(LineAssembler, KeepsALineOfTheMostLength) {
  LineAssembler a;
  const std::string longest(LineAssembler::kMaxLine, 'A');
  const auto seen = feed(a, longest + "\n");
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].event, Event::line);
  EXPECT_EQ(seen[0].line, longest);
}

TEST(LineAssembler, ReportsAnOverlongLineOnceAndDiscardsIt) {
  LineAssembler a;
  const std::string overlong(LineAssembler::kMaxLine + 1, 'B');
  auto seen = feed(a, overlong + "\nPING\n");
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[0].event, Event::too_long);
  EXPECT_EQ(seen[1].line, "PING") << "the next line is whole again";
  seen = feed(a, std::string(1000, 'C') + "\n");
  ASSERT_EQ(seen.size(), 1U) << "however long, one report";
  EXPECT_EQ(seen[0].event, Event::too_long);
}

TEST(LineAssembler, ReportsBinaryBytesAndDiscardsTheLine) {
  LineAssembler a;
  auto seen = feed(a, std::string("SE\x01T\n", 5) + "OK\tthen\n");
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[0].event, Event::binary);
  EXPECT_EQ(seen[1].event, Event::line);
  EXPECT_EQ(seen[1].line, "OK\tthen") << "a tab is text";
  seen = feed(a, "\xff\xfe\n");
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].event, Event::binary);
}

TEST(LineAssembler, AnOverlongBinaryLineIsTooLong) {
  LineAssembler a;
  const auto seen = feed(a, std::string(LineAssembler::kMaxLine + 5, '\x02') + "\n");
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].event, Event::too_long);
}

}  // namespace

// Number parsing and formatting for the operator link, without <cstdio>.
#include "firmware/text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace {

bool parse(const std::string& s, float& v) {
  return firmware::parse_float(s.data(), s.size(), v);
}

TEST(ParseFloat, AcceptsDecimalNumbers) {
  float v = 0.0F;
  EXPECT_TRUE(parse("1", v));
  EXPECT_EQ(v, 1.0F);
  EXPECT_TRUE(parse("-2.5", v));
  EXPECT_EQ(v, -2.5F);
  EXPECT_TRUE(parse("+0.25", v));
  EXPECT_EQ(v, 0.25F);
  EXPECT_TRUE(parse("3e2", v));
  EXPECT_EQ(v, 300.0F);
  EXPECT_TRUE(parse("1.5E-3", v));
  EXPECT_FLOAT_EQ(v, 0.0015F);
  EXPECT_TRUE(parse(".5", v));
  EXPECT_EQ(v, 0.5F);
  EXPECT_TRUE(parse("17.9", v));
  EXPECT_FLOAT_EQ(v, 17.9F);
  EXPECT_TRUE(parse("0", v));
  EXPECT_EQ(v, 0.0F);
  // Correctly rounded where one division does it: the same float as the literal.
  EXPECT_TRUE(parse("0.0005", v));
  EXPECT_EQ(v, 0.0005F);
  EXPECT_TRUE(parse("0.00098", v));
  EXPECT_EQ(v, 0.00098F);
  EXPECT_TRUE(parse("35.9", v));
  EXPECT_EQ(v, 35.9F);
}

TEST(ParseFloat, RefusesEverythingElse) {
  float v = 7.0F;
  for (const char* bad : {"",
                          "-",
                          "+",
                          ".",
                          "1.2.3",
                          "abc",
                          "1e",
                          "1e+",
                          "1e1000",
                          "1e39",
                          "nan",
                          "inf",
                          "0x10",
                          "1 ",
                          " 1",
                          "1,5",
                          "12345678901234567890",
                          "--1",
                          "1e-1000x",
                          "\x01"}) {
    EXPECT_FALSE(parse(bad, v)) << "'" << bad << "'";
  }
  EXPECT_EQ(v, 7.0F);  // untouched on failure
}

TEST(TextWriter, FormatsFixedPoint) {
  char buffer[64];
  firmware::TextWriter w(buffer, sizeof(buffer));
  w.fixed(17.904F, 2).character(' ').fixed(-0.0049F, 2).character(' ').fixed(2.999F, 2);
  w.character(' ').fixed(123.0F, 0).character(' ').fixed(std::nanf(""), 2);
  EXPECT_STREQ(buffer, "17.90 -0.00 3.00 123 nan");
}

TEST(TextWriter, NumbersReadBackTheSame) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> exponent(-3.0F, 4.0F);
  for (int i = 0; i < 2000; ++i) {
    const float value = std::pow(10.0F, exponent(rng)) * (i % 2 == 0 ? 1.0F : -1.0F);
    char buffer[48];
    firmware::TextWriter w(buffer, sizeof(buffer));
    w.number(value);
    float back = 0.0F;
    ASSERT_TRUE(firmware::parse_float(w.data(), w.size(), back)) << buffer;
    EXPECT_NEAR(back, value, std::abs(value) * 1e-6F) << buffer;  // seven significant digits
  }
}

TEST(TextWriter, NeverWritesPastItsBuffer) {
  char buffer[8];
  buffer[7] = 'X';
  firmware::TextWriter w(buffer, 7);  // the last byte is not the writer's
  w.text("a long line of text").integer(-1234567);
  EXPECT_TRUE(w.overflowed());
  EXPECT_EQ(w.size(), 6U);
  EXPECT_EQ(buffer[7], 'X');
  EXPECT_STREQ(buffer, "a long");
}

}  // namespace

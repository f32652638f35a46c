// stm32f407.ld against board.hpp: the script's flash regions and parameter-store symbols
// must be the constants the drivers and the store use. The script is read from the
// source tree (SAW_SOURCE_DIR), so an edit to either side without the other fails here.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "board/stm32f407/board.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)

// A linker-script expression of the kind the script uses: numbers (hex or decimal, with
// an optional K or M suffix) joined by + and -. Anything else is refused.
std::optional<std::int64_t> evaluate(const std::string& expression) {
  std::int64_t total = 0;
  int sign = 1;
  bool expect_number = true;
  std::size_t i = 0;
  while (i < expression.size()) {
    const char c = expression[i];
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (expect_number && std::isdigit(static_cast<unsigned char>(c)) != 0) {
      std::size_t used = 0;
      const std::int64_t n = std::stoll(expression.substr(i), &used, 0);
      i += used;
      std::int64_t scale = 1;
      if (i < expression.size() && (expression[i] == 'K' || expression[i] == 'M')) {
        scale = expression[i] == 'K' ? 1024 : 1024 * 1024;
        ++i;
      }
      total += sign * n * scale;
      expect_number = false;
    } else if (!expect_number && (c == '+' || c == '-')) {
      sign = c == '+' ? 1 : -1;
      expect_number = true;
      ++i;
    } else {
      return std::nullopt;
    }
  }
  if (expect_number) {
    return std::nullopt;  // empty, or ends in an operator
  }
  return total;
}

std::string without_comments(const std::string& script) {
  return std::regex_replace(script, std::regex(R"(/\*[\s\S]*?\*/)"), " ");
}

struct Region {
  std::int64_t origin;
  std::int64_t length;
};

std::optional<Region> region(const std::string& script, const std::string& name) {
  const std::regex line(name +
                        R"(\s*\([a-z]*\)\s*:\s*ORIGIN\s*=\s*([^,\n]+),\s*LENGTH\s*=\s*([^\n]+))");
  std::smatch m;
  const std::string text = without_comments(script);
  if (!std::regex_search(text, m, line)) {
    return std::nullopt;
  }
  const std::optional<std::int64_t> origin = evaluate(m[1].str());
  const std::optional<std::int64_t> length = evaluate(m[2].str());
  if (!origin || !length) {
    return std::nullopt;
  }
  return Region{*origin, *length};
}

std::optional<std::int64_t> symbol(const std::string& script, const std::string& name) {
  const std::regex line(R"((^|[\s;]))" + name + R"(\s*=\s*([^;]+);)");
  std::smatch m;
  const std::string text = without_comments(script);
  if (!std::regex_search(text, m, line)) {
    return std::nullopt;
  }
  return evaluate(m[2].str());
}

std::string read_script() {
  std::ifstream in(std::string(SAW_SOURCE_DIR) + "/board/stm32f407/stm32f407.ld");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Stm32f407LinkerScript, ExpressionsOfTheScriptKind) {
  EXPECT_EQ(evaluate("0x0800C000"), 0x0800C000);
  EXPECT_EQ(evaluate("16K"), 16384);
  EXPECT_EQ(evaluate("1024K - 48K"), 999424);
  EXPECT_EQ(evaluate("1M + 4"), 1048580);
  EXPECT_FALSE(evaluate("").has_value());
  EXPECT_FALSE(evaluate("16K -").has_value());
  EXPECT_FALSE(evaluate("ORIGIN(FLASH) + 4").has_value());
  EXPECT_FALSE(evaluate("4 * 4").has_value());
}

TEST(Stm32f407LinkerScript, ParserFindsOnlyWhatIsThere) {
  const std::string script =
      "/* FLASH (rx) : ORIGIN = 0x1, LENGTH = 1 */\n"
      "MEMORY\n{\n  BOOT (rx)  : ORIGIN = 0x08000000, LENGTH = 16K\n}\n"
      "__a = 0x10;\n__b = SIZEOF(.text);\n";
  ASSERT_TRUE(region(script, "BOOT").has_value());
  EXPECT_EQ(region(script, "BOOT")->length, 16384);
  EXPECT_FALSE(region(script, "FLASH").has_value());  // only in a comment
  EXPECT_EQ(symbol(script, "__a"), 0x10);
  EXPECT_FALSE(symbol(script, "__b").has_value());  // not a plain expression
  EXPECT_FALSE(symbol(script, "__c").has_value());
}

TEST(Stm32f407LinkerScript, FlashRegionsMatchTheBoard) {
  const std::string script = read_script();
  ASSERT_FALSE(script.empty()) << "stm32f407.ld not found under " << SAW_SOURCE_DIR;
  const std::optional<Region> boot = region(script, "BOOT");
  const std::optional<Region> flash = region(script, "FLASH");
  ASSERT_TRUE(boot.has_value());
  ASSERT_TRUE(flash.has_value());
  EXPECT_EQ(boot->origin, kFlashBase);
  EXPECT_EQ(boot->length, kBootRegionBytes);
  EXPECT_EQ(flash->origin, kCodeBase);
  EXPECT_EQ(flash->origin + flash->length, static_cast<std::int64_t>(kFlashBase) + kFlashBytes);
  // Nothing linked between the two: exactly the parameter window.
  EXPECT_EQ(boot->origin + boot->length, kParameterWindow.base());
  EXPECT_EQ(flash->origin, kParameterWindow.end());
}

TEST(Stm32f407LinkerScript, ParameterStoreSymbolsMatchTheBoard) {
  const std::string script = read_script();
  EXPECT_EQ(symbol(script, "__parameter_store_start"), kParameterWindow.base());
  EXPECT_EQ(symbol(script, "__parameter_store_end"), kParameterWindow.end());
}

TEST(Stm32f407LinkerScript, Budgets) {
  // docs/targets.md: 64 KiB of flash and 16 KiB of RAM, enforced by the script's ASSERTs.
  const std::string script = read_script();
  EXPECT_EQ(symbol(script, "__flash_budget"), 64 * 1024);
  EXPECT_EQ(symbol(script, "__ram_budget"), 16 * 1024);
  const std::optional<Region> ram = region(script, "RAM");
  ASSERT_TRUE(ram.has_value());
  EXPECT_EQ(ram->origin, 0x20000000);
  EXPECT_EQ(ram->length, 128 * 1024);
}

}  // namespace

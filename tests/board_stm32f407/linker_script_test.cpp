// stm32f407.ld against board.hpp: the script's flash regions and parameter-store symbols
// must be the constants the drivers and the store use. The script is read from the
// source tree (SAW_SOURCE_DIR), so an edit to either side without the other fails here.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <fstream>
#include <optional>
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

// Plain string scanning, not <regex>: GCC 12's std::regex trips -Wmaybe-uninitialized
// inside libstdc++ in the sanitizer build.
std::string without_comments(const std::string& script) {
  std::string out;
  std::size_t at = 0;
  while (at < script.size()) {
    const std::size_t open = script.find("/*", at);
    if (open == std::string::npos) {
      out += script.substr(at);
      break;
    }
    out += script.substr(at, open - at) + " ";
    const std::size_t close = script.find("*/", open + 2);
    at = close == std::string::npos ? script.size() : close + 2;
  }
  return out;
}

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.';
}

// Where `name` appears as a whole word, at or after `from`.
std::size_t find_word(const std::string& text, const std::string& name, std::size_t from = 0) {
  for (std::size_t at = text.find(name, from); at != std::string::npos;
       at = text.find(name, at + 1)) {
    const bool starts = at == 0 || !is_name_char(text[at - 1]);
    const bool ends = at + name.size() >= text.size() || !is_name_char(text[at + name.size()]);
    if (starts && ends) {
      return at;
    }
  }
  return std::string::npos;
}

// The text after `key` (then optional blanks and '=') up to the first of `stops`.
std::optional<std::string> value_after(const std::string& line, const std::string& key,
                                       const char* stops) {
  const std::size_t at = find_word(line, key);
  if (at == std::string::npos) {
    return std::nullopt;
  }
  std::size_t from = line.find_first_not_of(" \t", at + key.size());
  if (from == std::string::npos || line[from] != '=') {
    return std::nullopt;
  }
  ++from;
  const std::size_t to = line.find_first_of(stops, from);
  return line.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

struct Region {
  std::int64_t origin;
  std::int64_t length;
};

// "NAME (rx) : ORIGIN = ..., LENGTH = ..." inside MEMORY.
std::optional<Region> region(const std::string& script, const std::string& name) {
  const std::string text = without_comments(script);
  for (std::size_t at = find_word(text, name); at != std::string::npos;
       at = find_word(text, name, at + 1)) {
    const std::size_t eol = text.find('\n', at);
    const std::string line =
        text.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos || line.find("ORIGIN") == std::string::npos) {
      continue;
    }
    const auto origin_text = value_after(line, "ORIGIN", ",");
    const auto length_text = value_after(line, "LENGTH", "\n");
    if (!origin_text || !length_text) {
      return std::nullopt;
    }
    const std::optional<std::int64_t> origin = evaluate(*origin_text);
    const std::optional<std::int64_t> length = evaluate(*length_text);
    if (!origin || !length) {
      return std::nullopt;
    }
    return Region{*origin, *length};
  }
  return std::nullopt;
}

// "name = expression;" anywhere in the script.
std::optional<std::int64_t> symbol(const std::string& script, const std::string& name) {
  const std::string text = without_comments(script);
  for (std::size_t at = find_word(text, name); at != std::string::npos;
       at = find_word(text, name, at + 1)) {
    const auto value = value_after(text.substr(at), name, ";");
    if (value) {
      return evaluate(*value);
    }
  }
  return std::nullopt;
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
  // docs/targets.md: 80 KiB of flash, sectors 3 and 4, and 24 KiB of RAM, enforced by
  // the script's ASSERTs.
  const std::string script = read_script();
  EXPECT_EQ(symbol(script, "__flash_budget"), (16 + 64) * 1024);
  EXPECT_EQ(symbol(script, "__ram_budget"), 24 * 1024);
  const std::optional<Region> ram = region(script, "RAM");
  ASSERT_TRUE(ram.has_value());
  EXPECT_EQ(ram->origin, 0x20000000);
  EXPECT_EQ(ram->length, 128 * 1024);
}

}  // namespace

// docs/firmware.md prints the parameter and fault tables; this keeps them from drifting
// away from the code.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/faults.hpp"
#include "firmware/parameter_table.hpp"
#include "firmware/supervisor.hpp"

namespace {

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) {
    const auto first = cell.find_first_not_of(' ');
    const auto last = cell.find_last_not_of(' ');
    out.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return out;
}

// Rows of the markdown tables whose first cell is `name`, keyed by name.
std::map<std::string, std::vector<std::string>> rows() {
  std::ifstream doc(std::string(SAW_SOURCE_DIR) + "/docs/firmware.md");
  EXPECT_TRUE(doc.good());
  std::map<std::string, std::vector<std::string>> out;
  std::string line;
  while (std::getline(doc, line)) {
    if (line.rfind("| `", 0) == 0) {
      auto c = cells(line);
      out[c[0].substr(1, c[0].size() - 2)] = c;
    }
  }
  return out;
}

TEST(Docs, ParameterTableMatchesTheCode) {
  const auto table = rows();
  const firmware::Config defaults;
  for (const auto& p : firmware::kParameters) {
    const auto it = table.find(p.name);
    ASSERT_NE(it, table.end()) << p.name << " is not in docs/firmware.md";
    const auto& c = it->second;
    ASSERT_GE(c.size(), 6U);
    EXPECT_EQ(c[1], p.unit) << p.name;
    EXPECT_FLOAT_EQ(std::stof(c[2]), p.field.get(defaults)) << p.name << " default";
    EXPECT_FLOAT_EQ(std::stof(c[3]), p.minimum) << p.name << " minimum";
    EXPECT_FLOAT_EQ(std::stof(c[4]), p.maximum) << p.name << " maximum";
    ASSERT_GE(c.size(), 7U) << p.name << " has no type";
    const char* types[] = {"real", "count", "flag"};
    EXPECT_EQ(c[6], types[static_cast<int>(p.field.type())]) << p.name << " type";
  }
}

const char* const kReactionNames[] = {"warn", "feed hold", "controlled stop", "hand-over to backup",
                                      "immediate stop"};

TEST(Docs, FaultTableMatchesTheCode) {
  const auto table = rows();
  for (const auto& f : firmware::kFaults) {
    const auto it = table.find(f.name);
    ASSERT_NE(it, table.end()) << f.name << " is not in docs/firmware.md";
    const auto& c = it->second;
    ASSERT_GE(c.size(), 5U);
    EXPECT_EQ(c[3], kReactionNames[static_cast<int>(f.reaction)]) << f.name;
    EXPECT_EQ(std::stoi(c[4]), f.latency_periods) << f.name;
  }
}

// The rows of the table that follows `heading`, as cells.
std::vector<std::vector<std::string>> table_after(const std::string& heading) {
  std::ifstream doc(std::string(SAW_SOURCE_DIR) + "/docs/firmware.md");
  std::vector<std::vector<std::string>> out;
  std::string line;
  bool in_section = false;
  while (std::getline(doc, line)) {
    if (line == heading) {
      in_section = true;
    } else if (in_section && line.rfind("#", 0) == 0) {
      break;
    } else if (in_section && line.rfind("| ", 0) == 0 && line.rfind("| ---", 0) != 0 &&
               line.rfind("| #", 0) != 0) {
      out.push_back(cells(line));
    }
  }
  return out;
}

const char* hold_text(firmware::Hold h) {
  switch (h) {
    case firmware::Hold::first_sample:
      return "first sample";
    case firmware::Hold::two_samples:
      return "two samples";
    case firmware::Hold::three_samples:
      return "three samples";
    case firmware::Hold::low_current_time:
      return "0.2 s";
    case firmware::Hold::stuck_time:
      return "`sensor_stuck_time_s`";
    case firmware::Hold::lost_time:
      return "`tach_lost_time_s`";
    case firmware::Hold::ripple_time:
      return "1.5 ripple cycles at 0.8 of the entry feed, at least 40 ms";
    case firmware::Hold::backwards_time:
      return "0.1 s";
    case firmware::Hold::count_:
      break;
  }
  return "?";
}

TEST(Docs, TheFastCheckTableIsTheCodes) {
  const auto rows = table_after("### The 5 ms checks, as data");
  ASSERT_EQ(rows.size(), firmware::kFastCheckCount);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const firmware::FastCheck& check = firmware::kFastChecks[i];
    const auto& c = rows[i];
    ASSERT_GE(c.size(), 7U);
    EXPECT_EQ(c[0], std::to_string(i + 1));
    EXPECT_EQ(c[1], check.name);
    EXPECT_EQ(c[3], hold_text(check.hold)) << check.name;
    EXPECT_EQ(c[4], std::string("`") + firmware::info(check.fault).name + "`") << check.name;
    EXPECT_EQ(c[5], kReactionNames[static_cast<int>(check.reaction())]) << check.name;
    EXPECT_EQ(c[6], check.cause_persists ? "yes" : "no") << check.name;
  }
}

}  // namespace

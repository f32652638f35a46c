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
  }
}

TEST(Docs, FaultTableMatchesTheCode) {
  const auto table = rows();
  const char* reactions[] = {"warn", "feed hold", "controlled stop", "hand-over to backup",
                             "immediate stop"};
  for (const auto& f : firmware::kFaults) {
    const auto it = table.find(f.name);
    ASSERT_NE(it, table.end()) << f.name << " is not in docs/firmware.md";
    const auto& c = it->second;
    ASSERT_GE(c.size(), 5U);
    EXPECT_EQ(c[3], reactions[static_cast<int>(f.reaction)]) << f.name;
    EXPECT_EQ(std::stoi(c[4]), f.latency_periods) << f.name;
  }
}

}  // namespace

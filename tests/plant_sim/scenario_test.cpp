// The scenario loader: the paper's scenario loads, and every malformed field is refused
// with a message that names it.
#include "plant_sim/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

const std::string kProjectScenario =
    std::string(SAW_SOURCE_DIR) + "/tools/scenarios/paper-fig6.json";
const std::string kSharedScenario =
    std::string(SAW_SOURCE_DIR) + "/../shared/scenarios/paper-fig6.json";

nlohmann::json paper_json() {
  std::ifstream in(kProjectScenario);
  return nlohmann::json::parse(in);
}

TEST(ScenarioLoader, PaperScenarioLoads) {
  const auto load = plant_sim::load_scenario_file(kProjectScenario);
  ASSERT_TRUE(load.scenario) << load.error;
  const plant_sim::Scenario& s = *load.scenario;
  EXPECT_EQ(s.name, "paper-fig6");
  EXPECT_DOUBLE_EQ(s.log.length_m, 4.0);
  EXPECT_DOUBLE_EQ(s.log.entry_diameter_cm, 22.0);
  EXPECT_DOUBLE_EQ(s.log.exit_diameter_cm, 35.0);
  EXPECT_DOUBLE_EQ(s.log.hardness, 1.0);
  ASSERT_EQ(s.log.knots.size(), 1U);
  EXPECT_DOUBLE_EQ(s.log.knots[0].at_m, 1.2);
  EXPECT_DOUBLE_EQ(s.log.knots[0].length_m, 0.06);
  EXPECT_DOUBLE_EQ(s.log.knots[0].hardness, 1.8);
  EXPECT_TRUE(s.log.hardness_profile.empty());
  EXPECT_DOUBLE_EQ(s.saw.current_limit_a, 17.9);
  EXPECT_DOUBLE_EQ(s.saw.no_load_current_a, 18.0);
  EXPECT_DOUBLE_EQ(s.saw.load_coefficient_a_per_rpm_cm, 0.001196);
  EXPECT_DOUBLE_EQ(s.saw.load_time_constant_s, 0.15);
  EXPECT_DOUBLE_EQ(s.sensors.current_noise_a, 0.2);
  EXPECT_EQ(s.sensors.seed, 1U);
}

TEST(ScenarioLoader, ProjectCopyMatchesTheSharedReference) {
  if (!std::filesystem::exists(kSharedScenario)) {
    GTEST_SKIP() << "no ../shared here; the project copy stands on its own";
  }
  std::ifstream shared(kSharedScenario);
  EXPECT_EQ(nlohmann::json::parse(shared), paper_json());
}

TEST(ScenarioLoader, MissingFileAndBadJsonAreReported) {
  const auto missing = plant_sim::load_scenario_file("/nonexistent/scenario.json");
  EXPECT_FALSE(missing.scenario);
  EXPECT_NE(missing.error.find("cannot be opened"), std::string::npos);
  const auto bad = plant_sim::parse_scenario("{\"name\": \"x\",");
  EXPECT_FALSE(bad.scenario);
  EXPECT_NE(bad.error.find("not valid JSON"), std::string::npos);
}

struct Mutation {
  const char* key;  // the name the message must start with
  std::function<void(nlohmann::json&)> apply;
};

class MalformedScenario : public testing::TestWithParam<Mutation> {};

TEST_P(MalformedScenario, IsRefusedNamingTheKey) {
  nlohmann::json j = paper_json();
  GetParam().apply(j);
  const auto load = plant_sim::parse_scenario(j.dump());
  EXPECT_FALSE(load.scenario);
  EXPECT_EQ(load.error.rfind(std::string(GetParam().key) + ":", 0), 0U)
      << "message: " << load.error;
}

using J = nlohmann::json;
const Mutation kMutations[] = {
    {"name", [](J& j) { j.erase("name"); }},
    {"name", [](J& j) { j["name"] = ""; }},
    {"description", [](J& j) { j["description"] = 3; }},
    {"colour", [](J& j) { j["colour"] = "red"; }},
    {"log", [](J& j) { j.erase("log"); }},
    {"log", [](J& j) { j["log"] = 4.0; }},
    {"log.length_m", [](J& j) { j["log"].erase("length_m"); }},
    {"log.length_m", [](J& j) { j["log"]["length_m"] = 0.0; }},
    {"log.length_m", [](J& j) { j["log"]["length_m"] = 30.0; }},
    {"log.length_m", [](J& j) { j["log"]["length_m"] = "4"; }},
    {"log.lenght_m", [](J& j) { j["log"]["lenght_m"] = 4.0; }},
    {"log.entry_diameter_cm", [](J& j) { j["log"]["entry_diameter_cm"] = -22.0; }},
    {"log.exit_diameter_cm", [](J& j) { j["log"]["exit_diameter_cm"] = 500.0; }},
    {"log.hardness", [](J& j) { j["log"]["hardness"] = 0.0; }},
    {"log.hardness_profile", [](J& j) { j["log"]["hardness_profile"] = J::array(); }},
    {"log.hardness_profile[0]", [](J& j) { j["log"]["hardness_profile"] = {{0.5}}; }},
    {"log.hardness_profile[1].at_m",
     [](J& j) {
       j["log"]["hardness_profile"] = {{1.0, 1.0}, {0.5, 1.2}};
     }},
    {"log.hardness_profile[0].factor",
     [](J& j) {
       j["log"]["hardness_profile"] = {{1.0, 0.0}};
     }},
    {"log.hardness_profile[0].at_m",
     [](J& j) {
       j["log"]["hardness_profile"] = {{9.0, 1.0}};
     }},
    {"log.knots", [](J& j) { j["log"]["knots"] = J::object(); }},
    {"log.knots[0].at_m", [](J& j) { j["log"]["knots"][0]["at_m"] = 5.0; }},
    {"log.knots[0].length_m", [](J& j) { j["log"]["knots"][0]["length_m"] = 0.0; }},
    {"log.knots[0].length_m", [](J& j) { j["log"]["knots"][0]["length_m"] = 3.0; }},
    {"log.knots[0].hardness", [](J& j) { j["log"]["knots"][0].erase("hardness"); }},
    {"log.knots[0].size_m", [](J& j) { j["log"]["knots"][0]["size_m"] = 0.1; }},
    {"saw", [](J& j) { j.erase("saw"); }},
    {"saw.current_limit_a", [](J& j) { j["saw"]["current_limit_a"] = -1.0; }},
    {"saw.no_load_current_a", [](J& j) { j["saw"]["no_load_current_a"] = "18"; }},
    {"saw.load_coefficient_a_per_rpm_cm",
     [](J& j) { j["saw"]["load_coefficient_a_per_rpm_cm"] = 0.0; }},
    {"saw.load_time_constant_s", [](J& j) { j["saw"]["load_time_constant_s"] = 0.0; }},
    {"saw.voltage_v", [](J& j) { j["saw"]["voltage_v"] = 380; }},
    {"sensors", [](J& j) { j["sensors"] = J::array(); }},
    {"sensors.current_noise_a", [](J& j) { j["sensors"]["current_noise_a"] = -0.2; }},
    {"sensors.seed", [](J& j) { j["sensors"]["seed"] = -1; }},
    {"sensors.seed", [](J& j) { j["sensors"]["seed"] = 1.5; }},
    {"sensors.seed", [](J& j) { j["sensors"].erase("seed"); }},
    {"sensors.scan_accuracy_cm", [](J& j) { j["sensors"]["scan_accuracy_cm"] = -0.1; }},
    {"sensors.scan_accuracy_cm", [](J& j) { j["sensors"]["scan_accuracy_cm"] = 3.5; }},
    {"expected_faults", [](J& j) { j["expected_faults"] = "saw_jam"; }},
    {"expected_faults[1]",
     [](J& j) {
       j["expected_faults"] = {"saw_jam", 3};
     }},
    {"log.ovality", [](J& j) { j["log"]["ovality"] = 3.0; }},
    {"log.radial_hardness[1].at_share",
     [](J& j) {
       j["log"]["radial_hardness"] = {{0.5, 1.0}, {0.5, 1.2}};
     }},
    {"log.radial_hardness[0].at_share",
     [](J& j) {
       j["log"]["radial_hardness"] = {{1.5, 1.0}};
     }},
    {"log.whorls[0].branches",
     [](J& j) {
       j["log"]["whorls"] = {{{"at_m", 1.0}}};
     }},
    {"log.whorls[0].branches[0].rise_deg",
     [](J& j) {
       j["log"]["whorls"] = {{{"at_m", 1.0},
                              {"branches",
                               {{{"azimuth_deg", 0.0},
                                 {"rise_deg", 90.0},
                                 {"diameter_cm", 4.0},
                                 {"hardness", 2.0}}}}}};
     }},
    {"log.whorls[0].branches[0].colour",
     [](J& j) {
       j["log"]["whorls"] = {{{"at_m", 1.0},
                              {"branches",
                               {{{"azimuth_deg", 0.0},
                                 {"rise_deg", 30.0},
                                 {"diameter_cm", 4.0},
                                 {"hardness", 2.0},
                                 {"colour", "red"}}}}}};
     }},
    {"log.setworks.kerf_cm",
     [](J& j) {
       j["log"]["setworks"] = {{"first_offset_cm", 5.0}, {"boards_cm", {5.0}}};
     }},
    {"log.setworks.first_offset_cm",
     [](J& j) {
       j["log"]["setworks"] = {{"first_offset_cm", 30.0}, {"boards_cm", {5.0}}, {"kerf_cm", 0.4}};
     }},
    // The paper's log is 35 cm at its exit end: a third 10 cm board would put the plane
    // 21.2 cm behind the pith, past the bark there.
    {"log.setworks.boards_cm[2]",
     [](J& j) {
       j["log"]["setworks"] = {
           {"first_offset_cm", 10.0}, {"boards_cm", {10.0, 10.0, 10.0}}, {"kerf_cm", 0.4}};
     }},
    {"log.setworks.first_offset_cm",
     [](J& j) {
       // Outside the exit end's bark (17.5 cm); 11.5 cm, outside only the entry end's, is
       // an opening cut that enters the wood partway along.
       j["log"]["setworks"] = {{"first_offset_cm", 17.6}, {"boards_cm", {5.0}}, {"kerf_cm", 0.4}};
     }},
    {"saw.blade", [](J& j) { j["saw"]["blade"] = 44.5; }},
    {"saw.blade.fill",
     [](J& j) {
       j["saw"]["blade"] = {{"pitch_mm", 44.5}, {"gullet_area_mm2", 407.0}, {"speed_m_s", 35.0}};
     }},
    {"saw.blade.fill",
     [](J& j) {
       j["saw"]["blade"] = {
           {"pitch_mm", 44.5}, {"gullet_area_mm2", 407.0}, {"speed_m_s", 35.0}, {"fill", 1.2}};
     }},
    {"saw.blade.pitch_mm",
     [](J& j) {
       j["saw"]["blade"] = {
           {"pitch_mm", 2.0}, {"gullet_area_mm2", 407.0}, {"speed_m_s", 35.0}, {"fill", 0.6}};
     }},
    {"saw.blade.tpi",
     [](J& j) {
       j["saw"]["blade"] = {{"pitch_mm", 44.5},
                            {"gullet_area_mm2", 407.0},
                            {"speed_m_s", 35.0},
                            {"fill", 0.6},
                            {"tpi", 0.6}};
     }},
    {"(top level)", [](J& j) { j = J::array(); }},
};

INSTANTIATE_TEST_SUITE_P(EveryField, MalformedScenario, testing::ValuesIn(kMutations));

TEST(ScenarioLoader, OptionalFieldsAreOptionalAndProfilesLoad) {
  nlohmann::json j = paper_json();
  j.erase("description");
  j["log"].erase("knots");
  j["log"]["hardness_profile"] = {{0.0, 1.0}, {2.0, 1.3}, {4.0, 0.8}};
  const auto load = plant_sim::parse_scenario(j.dump());
  ASSERT_TRUE(load.scenario) << load.error;
  EXPECT_TRUE(load.scenario->log.knots.empty());
  ASSERT_EQ(load.scenario->log.hardness_profile.size(), 3U);
  EXPECT_DOUBLE_EQ(load.scenario->log.hardness_profile[1].factor, 1.3);
  EXPECT_TRUE(load.scenario->expected_faults.empty());
  EXPECT_EQ(load.scenario->sensors.scan_accuracy_cm, 0.0);  // an exact scanner
  j["sensors"]["scan_accuracy_cm"] = 0.5;
  EXPECT_EQ(plant_sim::parse_scenario(j.dump()).scenario->sensors.scan_accuracy_cm, 0.5);
  j["expected_faults"] = {"saw_jam"};
  const auto provoking = plant_sim::parse_scenario(j.dump());
  ASSERT_TRUE(provoking.scenario) << provoking.error;
  EXPECT_EQ(provoking.scenario->expected_faults, std::vector<std::string>{"saw_jam"});
}

// The named small softwood log carries its blade; a saw without one has none.
TEST(ScenarioLoader, ABladeIsOptionalAndLoadsWhole) {
  EXPECT_FALSE(plant_sim::parse_scenario(paper_json().dump()).scenario->saw.blade);
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/small-spruce.json");
  ASSERT_TRUE(load.scenario) << load.error;
  ASSERT_TRUE(load.scenario->saw.blade);
  const plant_sim::BladeSpec& b = *load.scenario->saw.blade;
  EXPECT_DOUBLE_EQ(b.pitch_mm, 44.5);
  EXPECT_DOUBLE_EQ(b.gullet_area_mm2, 407.0);
  EXPECT_DOUBLE_EQ(b.speed_m_s, 35.0);
  EXPECT_DOUBLE_EQ(b.fill, 0.6);
  // At its own limit a feed fills exactly its share: 0.6 x 407 mm^2 over 240 mm is a
  // 1.0175 mm bite, 0.800 m/s at 35 m/s over a 44.5 mm pitch.
  EXPECT_NEAR(b.feed_limit_m_s(24.0), 0.6 * 407.0 / 240.0 / 44.5 * 35.0, 1e-12);
  EXPECT_NEAR(b.fill_of(b.feed_limit_m_s(24.0), 24.0), 0.6, 1e-12);
  EXPECT_NEAR(b.fill_of(0.5 * b.feed_limit_m_s(24.0), 24.0), 0.3, 1e-12);
}

// The named whole log: every key of the whole log, and its passes.
TEST(ScenarioLoader, AWholeLogLoadsWithItsPasses) {
  const auto load = plant_sim::load_scenario_file(std::string(SAW_SOURCE_DIR) +
                                                  "/tools/scenarios/whorled-log.json");
  ASSERT_TRUE(load.scenario) << load.error;
  const plant_sim::LogSpec& log = load.scenario->log;
  EXPECT_DOUBLE_EQ(log.ovality, 1.05);
  EXPECT_EQ(log.radial_hardness.size(), 4U);
  ASSERT_EQ(log.whorls.size(), 4U);
  EXPECT_EQ(log.whorls[0].branches.size(), 5U);
  ASSERT_TRUE(log.setworks);
  EXPECT_EQ(log.setworks->boards_cm.size(), 5U);
  EXPECT_DOUBLE_EQ(log.setworks->kerf_cm, 0.4);
  EXPECT_FALSE(log.single_pass_law());
  EXPECT_TRUE(paper_json().is_object());
  const auto paper = plant_sim::load_scenario_file(kProjectScenario);
  ASSERT_TRUE(paper.scenario);
  EXPECT_TRUE(paper.scenario->log.single_pass_law()) << "a single-pass scenario stays one";
}

}  // namespace

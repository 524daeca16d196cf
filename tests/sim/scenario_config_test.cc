// Scenario files: the built-in ones load; typos and out-of-range values fail
// with the file, the field and the reason.

#include <gtest/gtest.h>

#include <fstream>

#include "common/config/scenario_loader.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::config {
namespace {

std::string error_of(const std::string& text) {
  auto result = parse_scenario(text, "bad.pbtxt");
  EXPECT_FALSE(result.is_ok()) << "accepted: " << text;
  return result.status().message();
}

TEST(ScenarioConfig, BuiltInsLoadWithDefaults) {
  const auto names = sim::builtin_scenario_names();
  EXPECT_EQ(names.size(), 4u);
  for (const std::string name : {"intersection", "urban_grid", "highway_merge", "scale"}) {
    auto scenario = sim::load_scenario(name);
    ASSERT_TRUE(scenario.is_ok()) << name << ": " << scenario.status().message();
    EXPECT_EQ(scenario->name(), name);
    EXPECT_EQ(scenario->rig().camera_size(), 6) << "default six-camera rig";
  }
  auto def = sim::load_scenario("intersection");
  EXPECT_EQ(def->connected().count(), 5);
  EXPECT_DOUBLE_EQ(def->rate_hz(), 5.0);
  EXPECT_EQ(def->rig().image_width(), 800);
  EXPECT_EQ(def->rig().image_height(), 450);
  EXPECT_GE(sim::load_scenario("scale")->connected().count(), 20);
  const auto rig = camera_rig_of(*def);
  EXPECT_NEAR(rig[0].fx, 571.3, 0.5) << "V2X-Sim-like intrinsics at half resolution";
}

TEST(ScenarioConfig, EmptyTextIsTheDefault) {
  auto scenario = parse_scenario("", "empty.pbtxt");
  ASSERT_TRUE(scenario.is_ok());
  EXPECT_EQ(scenario->connected().count(), 5);
}

TEST(ScenarioConfig, TypoNamesFileLineAndField) {
  const std::string m = error_of("name: \"x\"\ntown {\n  blokcs_x: 3\n}\n");
  EXPECT_NE(m.find("bad.pbtxt:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("blokcs_x"), std::string::npos) << m;
}

TEST(ScenarioConfig, BadEnumAndTypeAreParseErrors) {
  EXPECT_NE(error_of("town { layout: ROUNDABOUT }").find("ROUNDABOUT"), std::string::npos);
  EXPECT_NE(error_of("frames: \"many\"").find("bad.pbtxt:1:"), std::string::npos);
}

TEST(ScenarioConfig, OutOfRangeNamesTheField) {
  struct Case {
    std::string text, field;
  };
  const Case cases[] = {
      {"town { blocks_x: 0 }", "town.blocks_x"},
      {"rate_hz: -5", "rate_hz"},
      {"frames: 0", "frames"},
      {"connected { count: 0 }", "connected.count"},
      {"connected { speed_min_mps: 9 speed_max_mps: 3 }", "connected.speed_max_mps"},
      {"pedestrians { crossing_probability: 1.5 }", "pedestrians.crossing_probability"},
      {"rig { image_width: 0 }", "rig.image_width"},
      {"rig { camera { name: \"A\" fov_deg: 200 } }", "rig.camera[0].fov_deg"},
      {"rig { camera { name: \"A\" } camera { name: \"A\" } }", "rig.camera[1].name"},
      {"bev { n_ref: 9 }", "bev.n_ref"},
      {"bev { z_min_m: 0 z_max_m: 0.5 }", "bev.z_max_m"},
      {"town { block_size_m: 30 lanes_per_direction: 4 }", "town.block_size_m"},
      {"connected { count: 1 spawn { x_m: 1 } spawn { x_m: 2 } }", "connected.spawn"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of(c.text);
    EXPECT_EQ(m.rfind("bad.pbtxt: " + c.field + ":", 0), 0u) << c.text << " -> " << m;
  }
}

TEST(ScenarioConfig, MissingFileIsAnIoError) {
  auto result = load_scenario_file("/nonexistent/scenario.pbtxt");
  EXPECT_EQ(result.status().code(), ErrorCode::kIo);
  EXPECT_NE(result.status().message().find("/nonexistent/scenario.pbtxt"), std::string::npos);
}

TEST(ScenarioConfig, FileErrorsNameThePath) {
  const std::string path = ::testing::TempDir() + "/typo.pbtxt";
  std::ofstream(path) << "seed: 1\npedestrians { cuont: 3 }\n";
  auto result = sim::load_scenario(path);
  ASSERT_FALSE(result.is_ok());
  EXPECT_EQ(result.status().message().rfind(path + ":2:", 0), 0u) << result.status().message();
}

TEST(ScenarioConfig, DigestSeparatesScenarios) {
  auto a = sim::load_scenario("intersection"), b = sim::load_scenario("intersection");
  EXPECT_EQ(scenario_digest(*a), scenario_digest(*b));
  b->set_frames(7);
  b->set_rate_hz(10);
  EXPECT_EQ(scenario_digest(*a), scenario_digest(*b)) << "the clock is not part of the digest";
  b->set_seed(2);
  EXPECT_NE(scenario_digest(*a), scenario_digest(*b));
}

}  // namespace
}  // namespace actformer::config

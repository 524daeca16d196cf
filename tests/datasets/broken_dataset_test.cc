// Broken datasets are refused, never crash, and the error names the file
// and the field: a missing table, a dangling token, a missing image, a
// non-unit quaternion, a NaN (or infinite) number, an agent without cameras,
// and for OPV2V (no tokens, no quaternions) the missing frame file, the
// missing image, the NaN pose, the cav without cameras, a non-rigid
// extrinsic and text that is not YAML.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "datasets/opv2v_dataset.h"
#include "datasets/v2x_sim_dataset.h"
#include "tests/datasets/handmade_dataset.h"

namespace actformer::datasets {
namespace {

namespace fs = std::filesystem;

// The error opening the hand-made V2X-Sim dataset after `change` (tables), or "" when it opens.
std::string v2x_sim_error(const std::string& name, const std::function<void(nlohmann::json&)>& change,
                          const std::function<void(const std::string& root)>& after_writing = {}) {
  const testing::TestFolder scratch(name);
  const std::string root = scratch.path();
  nlohmann::json tables = testing::handmade_v2x_sim_tables();
  change(tables);
  testing::write_v2x_sim(root, "v2.0-mini", tables);
  if (after_writing) after_writing(root);
  auto dataset = V2xSimDataset::open(root, "v2.0-mini");
  return dataset.is_ok() ? "" : dataset.status().message();
}

void expect_names(const std::string& error, std::initializer_list<const char*> parts) {
  ASSERT_FALSE(error.empty()) << "the broken dataset was accepted";
  for (const char* part : parts) EXPECT_NE(error.find(part), std::string::npos) << "'" << part << "' missing from: " << error;
}

TEST(BrokenV2xSim, TheHandmadeDatasetOpens) { EXPECT_EQ(v2x_sim_error("v2x_valid", [](nlohmann::json&) {}), ""); }

TEST(BrokenV2xSim, MissingTableIsNamed) {
  expect_names(v2x_sim_error("v2x_missing_table", [](nlohmann::json& t) { t.erase("ego_pose"); }), {"v2.0-mini/ego_pose.json", "missing table"});
  expect_names(v2x_sim_error("v2x_missing_folder", [](nlohmann::json& t) { t = nlohmann::json::object(); }), {"v2.0-mini", "no table folder"});
}

TEST(BrokenV2xSim, DanglingTokenIsNamed) {
  expect_names(v2x_sim_error("v2x_dangling", [](nlohmann::json& t) { t["sample_data"][0]["ego_pose_token"] = "no_such_pose"; }),
               {"sample_data.json", "row 0", "ego_pose_token", "dangling token", "no_such_pose"});
  expect_names(v2x_sim_error("v2x_dangling_scene", [](nlohmann::json& t) { t["scene"][0]["first_sample_token"] = "gone"; }),
               {"scene.json", "first_sample_token", "dangling token"});
  expect_names(v2x_sim_error("v2x_no_log_tokens", [](nlohmann::json& t) { t["map"][0].erase("log_tokens"); }), {"map.json", "log_tokens", "missing"});
}

TEST(BrokenV2xSim, MissingImageIsNamed) {
  expect_names(v2x_sim_error("v2x_missing_image", [](nlohmann::json&) {},
                             [](const std::string& root) { fs::remove(root + "/sweeps/CAM_FRONT_id_1/scene_5_000005.jpg"); }),
               {"sample_data.json", "row 0", "filename", "sweeps/CAM_FRONT_id_1/scene_5_000005.jpg"});
}

TEST(BrokenV2xSim, NonUnitQuaternionIsNamed) {
  expect_names(v2x_sim_error("v2x_quaternion", [](nlohmann::json& t) { t["calibrated_sensor"][0]["rotation"] = {0.5, -0.5, 0.5, 0.0}; }),
               {"calibrated_sensor.json", "row 0", "rotation", "not a unit quaternion"});
  // x, y, z, w order read as w, x, y, z is still unit: caught by the conventions test instead.
}

TEST(BrokenV2xSim, NanAndInfinityAreNamed) {
  // JSON has no NaN: a table holding one is not JSON at all.
  expect_names(v2x_sim_error("v2x_nan", [](nlohmann::json&) {},
                             [](const std::string& root) {
                               const std::string path = root + "/v2.0-mini/ego_pose.json";
                               std::ifstream in(path);
                               std::string text((std::istreambuf_iterator<char>(in)), {});
                               std::ofstream(path) << testing::replace_once(text, "100.0", "NaN");
                             }),
               {"ego_pose.json", "not valid JSON", "line", "translation"});
  // Nor infinity: an overflowing number is refused where it stands.
  expect_names(v2x_sim_error("v2x_inf", [](nlohmann::json&) {},
                             [](const std::string& root) {
                               const std::string path = root + "/v2.0-mini/ego_pose.json";
                               std::ifstream in(path);
                               std::string text((std::istreambuf_iterator<char>(in)), {});
                               std::ofstream(path) << testing::replace_once(text, "100.0", "1e999");
                             }),
               {"ego_pose.json", "not valid JSON", "1e999"});
}

TEST(BrokenV2xSim, AgentWithoutCamerasIsNamed) {
  expect_names(v2x_sim_error("v2x_no_cameras",
                             [](nlohmann::json& t) {
                               t["sensor"].push_back({{"token", "sen_lidar_2"}, {"channel", "LIDAR_TOP_id_2"}, {"modality", "lidar"}});
                               t["calibrated_sensor"].push_back({{"token", "cs_lidar_2"}, {"sensor_token", "sen_lidar_2"}, {"translation", {0, 0, 1.8}},
                                                                 {"rotation", {1, 0, 0, 0}}, {"camera_intrinsic", nlohmann::json::array()}});
                               nlohmann::json lidar = t["sample_data"][0];
                               lidar["token"] = "sd_lidar_2";
                               lidar["calibrated_sensor_token"] = "cs_lidar_2";
                               lidar["filename"] = "sweeps/LIDAR_TOP_id_2/scene_5_000005.pcd.bin";
                               t["sample_data"].push_back(lidar);
                             }),
               {"sample_data.json", "agent 2", "has no camera"});
  expect_names(v2x_sim_error("v2x_camera_without_intrinsic", [](nlohmann::json& t) { t["calibrated_sensor"][0]["camera_intrinsic"] = nlohmann::json::array(); }),
               {"calibrated_sensor.json", "camera_intrinsic"});
}

TEST(BrokenV2xSim, UndecodableImageIsRefusedAtGrab) {
  const testing::TestFolder scratch("v2x_bad_image");
  const std::string root = scratch.path();
  testing::write_v2x_sim(root, "v2.0-mini", testing::handmade_v2x_sim_tables());
  std::ofstream(root + "/sweeps/CAM_FRONT_id_1/scene_5_000005.jpg") << "not an image";
  auto dataset = V2xSimDataset::open(root, "v2.0-mini");
  ASSERT_TRUE(dataset.is_ok()) << dataset.status().message();
  auto frame = (*dataset)->camera_frame(0, 0, 1);
  ASSERT_FALSE(frame.is_ok());
  expect_names(frame.status().message(), {"sample_data.json", "filename", "scene_5_000005.jpg", "cannot decode"});
  EXPECT_FALSE((*dataset)->camera_frame(0, 1, 1).is_ok());  // no such frame
  EXPECT_FALSE((*dataset)->camera_frame(0, 0, 7).is_ok());  // no such agent
}

// The error opening the hand-made OPV2V scenario with `first` as cav 641's file, or "".
std::string opv2v_error(const std::string& name, const std::string& first, const std::function<void(const std::string& scenario)>& after = {}) {
  const testing::TestFolder scratch(name);
  const std::string root = scratch.path();
  const std::string scenario = root + "/test/2021_08_18_19_48_05";
  testing::write_opv2v(scenario, first, testing::handmade_opv2v_yaml(testing::handmade_opv2v_second()));
  if (after) after(scenario);
  auto dataset = Opv2vDataset::open(root, "test");
  return dataset.is_ok() ? "" : dataset.status().message();
}

std::string first_yaml() { return testing::handmade_opv2v_yaml(testing::handmade_opv2v_first()); }

TEST(BrokenOpv2v, TheHandmadeDatasetOpens) { EXPECT_EQ(opv2v_error("opv2v_valid", first_yaml()), ""); }

TEST(BrokenOpv2v, MissingFrameFileIsNamed) {
  expect_names(opv2v_error("opv2v_missing_file", first_yaml(),
                           [](const std::string& scenario) {
                             fs::rename(scenario + "/650/000068.yaml", scenario + "/650/000070.yaml");
                           }),
               {"650/000068.yaml", "missing"});
}

TEST(BrokenOpv2v, MissingImageIsNamed) {
  expect_names(opv2v_error("opv2v_missing_image", first_yaml(), [](const std::string& scenario) { fs::remove(scenario + "/641/000068_camera0.png"); }),
               {"641/000068.yaml", "camera0", "000068_camera0.png"});
}

TEST(BrokenOpv2v, NanPoseIsNamed) {
  expect_names(opv2v_error("opv2v_nan", testing::replace_once(first_yaml(), "lidar_pose: [20.199999999999999", "lidar_pose: [.nan")),
               {"641/000068.yaml", "lidar_pose", "not finite"});
  expect_names(opv2v_error("opv2v_inf_extent", testing::replace_once(first_yaml(), "extent: [2.2999999999999998", "extent: [.inf")),
               {"641/000068.yaml", "vehicles.650.extent", "not finite"});
}

TEST(BrokenOpv2v, CavWithoutCamerasIsNamed) {
  std::string text = first_yaml();
  text = testing::replace_once(text, "camera0:", "camera_unused:");
  expect_names(opv2v_error("opv2v_no_cameras", text), {"641/000068.yaml", "camera0", "no cameras"});
}

TEST(BrokenOpv2v, NonRigidExtrinsicAndBadYamlAreNamed) {
  const std::string first = first_yaml();
  const std::string skewed = testing::replace_once(first, "  extrinsic:\n  - [", "  extrinsic:\n  - [3");  // the first entry now > 3
  expect_names(opv2v_error("opv2v_extrinsic", skewed), {"641/000068.yaml", "camera0.extrinsic", "rigid"});
  expect_names(opv2v_error("opv2v_not_yaml", "true_ego_pos: [1, 2\n  - : ]]"), {"641/000068.yaml", "not valid YAML"});
  expect_names(opv2v_error("opv2v_missing_pose", testing::replace_once(first, "true_ego_pos:", "old_ego_pos:")), {"641/000068.yaml", "true_ego_pos", "missing"});
}

}  // namespace
}  // namespace actformer::datasets

#include "tests/datasets/handmade_dataset.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace actformer::datasets::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

void write_grey_image(const fs::path& path, int width, int height) {
  fs::create_directories(path.parent_path());
  cv::imwrite(path.string(), cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 100, 110)));
}

nlohmann::json list(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
nlohmann::json list(const std::array<double, 4>& v) { return {v[0], v[1], v[2], v[3]}; }

std::string numbers(const double* v, int n) {
  std::string text = "[";
  for (int i = 0; i < n; ++i) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v[i]);
    text += (i ? ", " : "") + std::string(buffer);
  }
  return text + "]";
}

}  // namespace

// OpenCDA's x_to_world_transformation, written out for the test's own use.
Matrix44 x_to_world(const std::array<double, 6>& p) {
  const double r = p[3] * kPi / 180, y = p[4] * kPi / 180, pi = p[5] * kPi / 180;
  const double cy = std::cos(y), sy = std::sin(y), cr = std::cos(r), sr = std::sin(r), cp = std::cos(pi), sp = std::sin(pi);
  return {{{cp * cy, cy * sp * sr - sy * cr, -cy * sp * cr - sy * sr, p[0]},
           {sy * cp, sy * sp * sr + cy * cr, -sy * sp * cr + cy * sr, p[1]},
           {sp, -cp * sr, cp * cr, p[2]},
           {0, 0, 0, 1}}};
}

// The inverse of a rigid 4 x 4: R^T, -R^T t.
Matrix44 inverse(const Matrix44& m) {
  Matrix44 out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i][j] = m[j][i];
    out[i][3] = -(m[0][i] * m[0][3] + m[1][i] * m[1][3] + m[2][i] * m[2][3]);
  }
  out[3][3] = 1;
  return out;
}

Matrix44 product(const Matrix44& a, const Matrix44& b) {
  Matrix44 out{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) out[i][j] += a[i][k] * b[k][j];
  return out;
}

TestFolder::TestFolder(const std::string& name)
    : path_((fs::temp_directory_path() / ("actformer_datasets_" + std::to_string(::getpid()) + "_" + name)).string()) {
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TestFolder::~TestFolder() {
  std::error_code error;
  if (!::testing::Test::HasFailure()) fs::remove_all(path_, error);
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("replace_once: no '" + from + "' in the text");
  return text.replace(at, from.size(), to);
}

nlohmann::json handmade_v2x_sim_tables() {
  using nlohmann::json;
  json t;
  t["log"] = json::array({{{"token", "log0"}, {"logfile", "town05"}, {"vehicle", "v"}, {"date_captured", "2021-01-01"}, {"location", "town05"}}});
  t["map"] = json::array({{{"token", "map0"}, {"log_tokens", {"log0"}}, {"category", "semantic_prior"}, {"filename", "maps/town05.png"}}});
  t["category"] = json::array({{{"token", "cat_car"}, {"name", "vehicle.car"}, {"description", ""}}});
  t["attribute"] = json::array({{{"token", "att_moving"}, {"name", "vehicle.moving"}, {"description", ""}}});
  t["visibility"] = json::array({{{"token", "4"}, {"level", "v80-100"}, {"description", ""}}});
  t["sensor"] = json::array({{{"token", "sen_front_1"}, {"channel", "CAM_FRONT_id_1"}, {"modality", "camera"}},
                             {{"token", "sen_rsu"}, {"channel", "CAM_id_0_1"}, {"modality", "camera"}}});
  t["calibrated_sensor"] = json::array(
      {{{"token", "cs_front_1"}, {"sensor_token", "sen_front_1"}, {"translation", {1.5, 0.1, 1.6}}, {"rotation", list(kCameraRotationWxyz)},
        {"camera_intrinsic", {{1142.5, 0.0, 800.0}, {0.0, 1142.5, 450.0}, {0.0, 0.0, 1.0}}}},
       {{"token", "cs_rsu"}, {"sensor_token", "sen_rsu"}, {"translation", {0.0, 0.0, 6.0}}, {"rotation", {0.5, -0.5, 0.5, -0.5}},
        {"camera_intrinsic", {{1142.5, 0.0, 800.0}, {0.0, 1142.5, 450.0}, {0.0, 0.0, 1.0}}}}});
  t["ego_pose"] = json::array({{{"token", "ep_1"}, {"timestamp", 5}, {"rotation", list(kEgoRotationWxyz)}, {"translation", {100.0, 50.0, 0.3}}},
                               {{"token", "ep_rsu"}, {"timestamp", 5}, {"rotation", {1.0, 0.0, 0.0, 0.0}}, {"translation", {90.0, 40.0, 0.0}}}});
  t["instance"] = json::array({{{"token", "inst_car"}, {"category_token", "cat_car"}, {"nbr_annotations", 1}, {"first_annotation_token", "ann_car"},
                                {"last_annotation_token", "ann_car"}}});
  t["scene"] = json::array({{{"token", "scene5"}, {"log_token", "log0"}, {"nbr_samples", 1}, {"first_sample_token", "s5"},
                             {"last_sample_token", "s5"}, {"name", "scene_5"}, {"description", ""}}});
  t["sample"] = json::array({{{"token", "s5"}, {"timestamp", 5}, {"scene_token", "scene5"}, {"prev", ""}, {"next", ""}}});
  t["sample_data"] = json::array(
      {{{"token", "sd_front_1"}, {"sample_token", "s5"}, {"ego_pose_token", "ep_1"}, {"calibrated_sensor_token", "cs_front_1"}, {"timestamp", 5},
        {"fileformat", "jpg"}, {"is_key_frame", true}, {"height", 900}, {"width", 1600}, {"filename", "sweeps/CAM_FRONT_id_1/scene_5_000005.jpg"},
        {"prev", ""}, {"next", ""}},
       {{"token", "sd_rsu"}, {"sample_token", "s5"}, {"ego_pose_token", "ep_rsu"}, {"calibrated_sensor_token", "cs_rsu"}, {"timestamp", 5},
        {"fileformat", "jpg"}, {"is_key_frame", true}, {"height", 900}, {"width", 1600}, {"filename", "sweeps/CAM_id_0_1/scene_5_000005.jpg"},
        {"prev", ""}, {"next", ""}}});
  t["sample_annotation"] = json::array({{{"token", "ann_car"}, {"sample_token", "s5"}, {"instance_token", "inst_car"}, {"visibility_token", "4"},
                                         {"attribute_tokens", {"att_moving"}}, {"translation", list(kBoxTranslation)}, {"size", {1.9, 4.5, 1.6}},
                                         {"rotation", list(kBoxRotationWxyz)}, {"prev", ""}, {"next", ""}, {"num_lidar_pts", {0, 12}},
                                         {"num_radar_pts", 0}}});
  return t;
}

void write_v2x_sim(const std::string& root, const std::string& version, const nlohmann::json& tables) {
  for (const auto& [name, rows] : tables.items()) write_file(fs::path(root) / version / (name + ".json"), rows.dump(1));
  for (const nlohmann::json& row : tables.value("sample_data", nlohmann::json::array())) {
    const fs::path file = fs::path(root) / row["filename"].get<std::string>();
    if (file.extension() == ".jpg" || file.extension() == ".png") {
      write_grey_image(file, row["width"].get<int>(), row["height"].get<int>());
    } else {
      write_file(file, "not read");  // a LiDAR sweep
    }
  }
}

double opv2v_focal() { return 800.0 / (2.0 * std::tan(100.0 * kPi / 360.0)); }

std::string handmade_opv2v_yaml(const Opv2vHandmade& f) {
  const auto extrinsic = product(inverse(x_to_world(f.camera_cords)), x_to_world(f.lidar_pose));
  std::string text = "camera0:\n  cords: " + numbers(f.camera_cords.data(), 6) + "\n  extrinsic:\n";
  for (const auto& row : extrinsic) text += "  - " + numbers(row.data(), 4) + "\n";
  const double k[3][3] = {{opv2v_focal(), 0, 400}, {0, opv2v_focal(), 300}, {0, 0, 1}};
  text += "  intrinsic:\n";
  for (const auto& row : k) text += "  - " + numbers(row, 3) + "\n";
  text += "ego_speed: 18.5\n";
  text += "lidar_pose: " + numbers(f.lidar_pose.data(), 6) + "\n";
  text += "plan_trajectory:\n- [1.0, 2.0, 3.0]\n";
  text += "predicted_ego_pos: " + numbers(f.true_ego_pos.data(), 6) + "\n";
  text += "true_ego_pos: " + numbers(f.true_ego_pos.data(), 6) + "\n";
  text += "vehicles:\n  " + std::to_string(f.other) + ":\n";
  text += "    angle: " + numbers(f.other_angle.data(), 3) + "\n";
  text += "    center: " + numbers(f.other_center.data(), 3) + "\n";
  text += "    extent: " + numbers(f.other_extent.data(), 3) + "\n";
  text += "    location: " + numbers(f.other_location.data(), 3) + "\n";
  text += "    speed: 20.1\n";
  return text;
}

void write_opv2v(const std::string& scenario_folder, const std::string& first_yaml, const std::string& second_yaml) {
  const fs::path scenario(scenario_folder);
  write_file(scenario / "641" / "000068.yaml", first_yaml);
  write_file(scenario / "650" / "000068.yaml", second_yaml);
  write_grey_image(scenario / "641" / "000068_camera0.png", 800, 600);
  write_grey_image(scenario / "650" / "000068_camera0.png", 800, 600);
}

Opv2vHandmade handmade_opv2v_first() {
  Opv2vHandmade f;
  f.true_ego_pos = {20.0, 30.0, 0.1, 0.5, 10.0, -1.0};
  f.lidar_pose = {20.2, 30.1, 1.95, 0.5, 10.0, -1.0};
  f.camera_cords = {22.4, 30.4, 1.1, 2.0, 10.0, -5.0};
  f.other = 650;
  f.other_location = {35.0, 34.0, 0.0};
  f.other_center = {0.1, 0.0, 0.75};
  f.other_angle = {0.0, 25.0, 0.0};
  f.other_extent = {2.3, 1.0, 0.75};
  return f;
}

Opv2vHandmade handmade_opv2v_second() {
  Opv2vHandmade f;
  f.true_ego_pos = {35.0, 34.0, 0.0, 0.0, 25.0, 0.0};
  f.lidar_pose = {35.0, 34.0, 1.9, 0.0, 25.0, 0.0};
  f.camera_cords = {37.0, 35.0, 1.0, 0.0, 25.0, 0.0};
  f.other = 641;
  f.other_location = {20.0, 30.0, 0.1};
  f.other_center = {0.0, 0.0, 0.8};
  f.other_angle = {0.0, 10.0, 0.0};
  f.other_extent = {2.2, 0.95, 0.8};
  return f;
}

}  // namespace actformer::datasets::testing

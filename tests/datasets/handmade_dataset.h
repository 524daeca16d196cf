#pragma once
// Small hand-made datasets in the real formats' layouts, written by the
// tests themselves (no code of ours writes them): one V2X-Sim scene of one
// sample seen by agent 1's one camera, with one annotated car, and one OPV2V
// scenario frame of two cavs with one camera each, each listing the other
// as a vehicle. The tests change them (a field, a file) before writing, to
// check the conventions and the refusals.

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace actformer::datasets::testing {

// A fresh, empty folder for one test, removed when it goes out of scope
// unless the test has failed (then kept, to look at).
class TestFolder {
 public:
  explicit TestFolder(const std::string& name);
  ~TestFolder();
  TestFolder(const TestFolder&) = delete;
  TestFolder& operator=(const TestFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The V2X-Sim tables: {"scene": [...], "sample": [...], ...}, all thirteen.
// The camera is 1600 x 900, fx = fy = 1142.5, cx = 800, cy = 450, mounted
// (calibrated_sensor) with the rotation kCameraRotationWxyz at (1.5, 0.1,
// 1.6); the ego pose is kEgoRotationWxyz at (100, 50, 0.3); the car's box
// centre is kBoxTranslation, size w, l, h = 1.9, 4.5, 1.6, rotation kBoxRotationWxyz.
nlohmann::json handmade_v2x_sim_tables();
// nuScenes' front camera rotation (0.5, -0.5, 0.5, -0.5) turned 10 degrees left about the ego z.
inline constexpr std::array<double, 4> kCameraRotationWxyz = {0.5416752204197018, -0.5416752204197018, 0.4545194776720437, -0.4545194776720437};
inline constexpr std::array<double, 4> kEgoRotationWxyz = {0.9659258262890683, 0.0, 0.0, 0.25881904510252074};  // yaw 30 degrees
inline constexpr std::array<double, 4> kBoxRotationWxyz = {0.8660254037844387, 0.0, 0.0, 0.5};                 // yaw 60 degrees
inline constexpr std::array<double, 3> kBoxTranslation = {112.0, 60.0, 0.8};
// Writes the tables into <root>/<version>/ and a grey image for every sample_data filename.
void write_v2x_sim(const std::string& root, const std::string& version, const nlohmann::json& tables);

// One OPV2V frame file of cav `cav` seeing vehicle `other`: the text, with
// the poses given ([x, y, z, roll, yaw, pitch], CARLA degrees); the camera
// is 800 x 600 at 100 degrees (fx = 400 / tan(50 deg)), its extrinsic
// lidar -> camera computed as OpenCDA's dumper does.
struct Opv2vHandmade {
  std::array<double, 6> true_ego_pos{}, lidar_pose{}, camera_cords{};
  std::array<double, 3> other_location{}, other_center{}, other_angle{}, other_extent{};
  int other = 0;
};
std::string handmade_opv2v_yaml(const Opv2vHandmade& frame);
// The two-cav scenario <root>/<split>/<scenario>/{641,650}/000068.yaml and
// 000068_camera0.png (800 x 600); cav 641 gets `first`, 650 `second`.
void write_opv2v(const std::string& scenario_folder, const std::string& first_yaml, const std::string& second_yaml);
Opv2vHandmade handmade_opv2v_first();   // cav 641 at (20, 30), yaw 10, camera pitched -5 and rolled 2
Opv2vHandmade handmade_opv2v_second();  // cav 650 ahead of it

// The OPV2V camera intrinsic's focal length.
double opv2v_focal();

// The datasets' own math, written out from their formulas (the tests' oracles):
// OpenCDA's / OpenCOOD's x_to_world of a [x, y, z, roll, yaw, pitch] pose in
// CARLA degrees, a rigid inverse and a product of 4 x 4 row-major matrices.
using Matrix44 = std::array<std::array<double, 4>, 4>;
Matrix44 x_to_world(const std::array<double, 6>& pose);
Matrix44 inverse(const Matrix44& m);
Matrix44 product(const Matrix44& a, const Matrix44& b);

// Replaces the first `from` in `text` (which must hold it) by `to`.
std::string replace_once(std::string text, const std::string& from, const std::string& to);

}  // namespace actformer::datasets::testing

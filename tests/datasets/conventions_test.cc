// Conventions by hand: a box at a known global pose, in a small hand-made
// dataset of each format, projects through what our reader hands out (the
// camera frame's pose, mount and intrinsics, the annotation in the
// project's conventions) to the pixel the dataset's own math gives, written
// out here from its formulas: nuScenes' w, x, y, z quaternions and its
// box corners (size w, l, h), and OpenCOOD's x_to_world with roll, yaw,
// pitch in degrees in CARLA's left-handed world, the lidar -> camera
// extrinsic and the UE4 -> OpenCV remap (x, y, z) -> (y, -z, x).

#include <cmath>

#include <gtest/gtest.h>

#include "datasets/opv2v_dataset.h"
#include "datasets/recorded_camera_source.h"
#include "datasets/v2x_sim_dataset.h"
#include "tests/datasets/handmade_dataset.h"

namespace actformer::datasets {
namespace {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z

// nuScenes / pyquaternion: v' = q v q*, by the Hamilton product.
Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat p = {0, v[0], v[1], v[2]};
  const auto mul = [](const Quat& a, const Quat& b) -> Quat {
    return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
  };
  const Quat r = mul(mul(q, p), {q[0], -q[1], -q[2], -q[3]});
  return {r[1], r[2], r[3]};
}
Quat conjugate(const Quat& q) { return {q[0], -q[1], -q[2], -q[3]}; }

// The pixel our reader's outputs give for a world point (docs/CONVENTIONS.md).
Eigen::Vector2d our_pixel(const vehicle::CameraFrame& frame, const Eigen::Vector3d& world_point, double* depth) {
  const geometry::PinholeCamera& camera = frame.cameras.at(0).camera;
  const geometry::Mat4 camera_T_world = geometry::inverse_rigid(frame.world_T_vehicle * camera.vehicle_T_camera);
  const Eigen::Vector3d p = (camera_T_world * world_point.homogeneous()).head<3>();
  *depth = p.z();
  return {camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy};
}

// A corner of a recorded box: +length/2 along its heading, `side` * width/2 to its left, +height/2.
Eigen::Vector3d corner_of(const RecordedBox& box, double side) {
  return box.center + Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(box.size.x() / 2, side * box.size.y() / 2, box.size.z() / 2);
}

TEST(DatasetConventions, V2xSimBoxProjectsWhereNuScenesMathSaysForWxyzQuaternions) {
  const testing::TestFolder scratch("v2x_conventions");
  const std::string root = scratch.path();
  nlohmann::json tables = testing::handmade_v2x_sim_tables();
  testing::write_v2x_sim(root, "v2.0-mini", tables);

  // The oracle: nuScenes' Box corners (x along the length, y along the width),
  // then global -> ego -> camera with the inverse quaternions, then view_points.
  const double w = 1.9, l = 4.5, h = 1.6;
  const Vec3 local = {l / 2, w / 2, h / 2};
  const Vec3 r = rotate(testing::kBoxRotationWxyz, local);
  const Vec3 corner = {testing::kBoxTranslation[0] + r[0], testing::kBoxTranslation[1] + r[1], testing::kBoxTranslation[2] + r[2]};
  Vec3 p = rotate(conjugate(testing::kEgoRotationWxyz), {corner[0] - 100.0, corner[1] - 50.0, corner[2] - 0.3});
  p = rotate(conjugate(testing::kCameraRotationWxyz), {p[0] - 1.5, p[1] - 0.1, p[2] - 1.6});
  const double u_oracle = (1142.5 * p[0] + 800.0 * p[2]) / p[2], v_oracle = (1142.5 * p[1] + 450.0 * p[2]) / p[2];

  auto source = V2xSimSource::open(root, "v2.0-mini", "scene_5", 1);
  ASSERT_TRUE(source.is_ok()) << source.status().message();
  auto frame = (*source)->grab({0, 0, false, 0});
  ASSERT_TRUE(frame.is_ok()) << frame.status().message();
  auto boxes = (*source)->annotations(0);
  ASSERT_TRUE(boxes.is_ok()) << boxes.status().message();
  ASSERT_EQ(boxes->size(), 1u);
  EXPECT_EQ((*boxes)[0].object_class, BoxClass::kCar);
  EXPECT_NEAR((*boxes)[0].size.x(), l, 1e-12);  // w, l, h became l, w, h
  EXPECT_NEAR((*boxes)[0].size.y(), w, 1e-12);
  ASSERT_EQ(frame->cameras.size(), 1u);
  EXPECT_EQ(frame->cameras[0].name, "CAM_FRONT");

  double depth = 0;
  const Eigen::Vector2d ours = our_pixel(*frame, corner_of((*boxes)[0], +1.0), &depth);
  EXPECT_GT(p[2], 1.0);
  EXPECT_GT(depth, 1.0);
  EXPECT_GT(u_oracle, 0);
  EXPECT_LT(u_oracle, 1600);
  EXPECT_GT(v_oracle, 0);
  EXPECT_LT(v_oracle, 900);
  EXPECT_NEAR(ours.x(), u_oracle, 1e-6);
  EXPECT_NEAR(ours.y(), v_oracle, 1e-6);
  EXPECT_NEAR(depth, p[2], 1e-9);

  // The road-side unit (agent 0) is not an agent of the scene.
  auto dataset = V2xSimDataset::open(root, "v2.0-mini");
  ASSERT_TRUE(dataset.is_ok());
  EXPECT_EQ((*dataset)->scenes().at(0).agents, std::vector<uint32_t>{1});
}

TEST(DatasetConventions, Opv2vBoxProjectsWhereOpenCoodMathSaysInLeftHandedDegrees) {
  const testing::TestFolder scratch("opv2v_conventions");
  const std::string root = scratch.path();
  const testing::Opv2vHandmade first = testing::handmade_opv2v_first(), second = testing::handmade_opv2v_second();
  testing::write_opv2v(root + "/test/2021_08_18_19_48_05", testing::handmade_opv2v_yaml(first), testing::handmade_opv2v_yaml(second));

  // The oracle: cav 641 sees vehicle 650. OpenCOOD's object pose
  // (location + center, angle) and create_bbx corner (+x, +y, +z extents),
  // world -> lidar (inverse of x_to_world(lidar_pose)) -> camera (extrinsic,
  // here rebuilt as the dumper computes it), (x, y, z) -> (y, -z, x), K.
  const std::array<double, 6> object_pose = {first.other_location[0] + first.other_center[0], first.other_location[1] + first.other_center[1],
                                             first.other_location[2] + first.other_center[2], first.other_angle[0], first.other_angle[1], first.other_angle[2]};
  const testing::Matrix44 object_to_world = testing::x_to_world(object_pose);
  const double local[4] = {first.other_extent[0], first.other_extent[1], first.other_extent[2], 1.0};
  double world[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) world[i] += object_to_world[i][k] * local[k];
  const testing::Matrix44 extrinsic = testing::product(testing::inverse(testing::x_to_world(first.camera_cords)), testing::x_to_world(first.lidar_pose));
  const testing::Matrix44 world_to_camera = testing::product(extrinsic, testing::inverse(testing::x_to_world(first.lidar_pose)));
  double ue[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) ue[i] += world_to_camera[i][k] * world[k];
  const double cv[3] = {ue[1], -ue[2], ue[0]};
  const double f = testing::opv2v_focal();
  const double u_oracle = (f * cv[0] + 400.0 * cv[2]) / cv[2], v_oracle = (f * cv[1] + 300.0 * cv[2]) / cv[2];

  auto source = Opv2vSource::open(root, "test", "2021_08_18_19_48_05", 641);
  ASSERT_TRUE(source.is_ok()) << source.status().message();
  auto frame = (*source)->grab({0, 0, false, 0});
  ASSERT_TRUE(frame.is_ok()) << frame.status().message();
  auto boxes = (*source)->annotations(0);
  ASSERT_TRUE(boxes.is_ok()) << boxes.status().message();
  const RecordedBox* other = nullptr;
  for (const RecordedBox& b : *boxes) {
    if (b.instance == "650") other = &b;
  }
  ASSERT_NE(other, nullptr);
  EXPECT_EQ(boxes->size(), 2u);  // each cav lists the other
  EXPECT_NEAR(other->size.x(), 2 * first.other_extent[0], 1e-12);  // extents are half sizes

  double depth = 0;
  // CARLA's +y (right) is the project's -y: the corner with +y extent is on the box's right.
  const Eigen::Vector2d ours = our_pixel(*frame, corner_of(*other, -1.0), &depth);
  EXPECT_GT(cv[2], 1.0);
  EXPECT_GT(u_oracle, 0);
  EXPECT_LT(u_oracle, 800);
  EXPECT_GT(v_oracle, 0);
  EXPECT_LT(v_oracle, 600);
  EXPECT_NEAR(ours.x(), u_oracle, 1e-6);
  EXPECT_NEAR(ours.y(), v_oracle, 1e-6);
  EXPECT_NEAR(depth, cv[2], 1e-9);
  EXPECT_EQ((*source)->scene().file_indices, std::vector<uint64_t>{68});
}

TEST(DatasetConventions, CarlaPosesRoundTripThroughMatrices) {
  const CarlaPose pose = {3.0, -4.0, 1.5, 7.0, -120.0, 12.0};
  const CarlaPose back = carla_pose_of(carla_x_to_world(pose));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back[i], pose[i], 1e-9) << i;
  // A CARLA yaw of +90 degrees (to the right, clockwise from above) is the project's -90 degrees.
  const geometry::Mat4 turned = project_of_carla(carla_x_to_world({0, 0, 0, 0, 90.0, 0}));
  EXPECT_NEAR(std::atan2(turned(1, 0), turned(0, 0)), -M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace actformer::datasets

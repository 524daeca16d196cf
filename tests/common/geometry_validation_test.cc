// Bad input to the geometry and sampling APIs fails with a clear error.

#include <gtest/gtest.h>

#include <limits>

#include "common/geometry/hit_set.h"
#include "common/sampling/bilinear_sampler.h"

namespace actformer::geometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

PinholeCamera good_camera() {
  PinholeCamera cam;
  cam.width = 800;
  cam.height = 450;
  cam.fx = cam.fy = 571;
  cam.cx = 400;
  cam.cy = 225;
  cam.vehicle_T_camera = camera_mount({1.5, 0, 1.6}, 0.0);
  return cam;
}

void expect_invalid(const Status& status, const std::string& fragment) {
  EXPECT_EQ(status.code(), ErrorCode::kInvalidArgument) << status.to_string();
  EXPECT_NE(status.message().find(fragment), std::string::npos) << status.to_string();
}

TEST(GeometryValidation, NonFinitePosesAreRejected) {
  Mat4 bad = Mat4::Identity();
  bad(0, 3) = kNaN;
  expect_invalid(CameraProjector::create(good_camera(), bad, Mat4::Identity()).status(), "world_T_vehicle has a non-finite");
  bad(0, 3) = kInf;
  expect_invalid(CameraProjector::create(good_camera(), Mat4::Identity(), bad).status(), "world_T_ego has a non-finite");
  PinholeCamera cam = good_camera();
  cam.vehicle_T_camera(1, 1) = kNaN;
  expect_invalid(CameraProjector::create(cam, Mat4::Identity(), Mat4::Identity()).status(), "vehicle_T_camera");
}

TEST(GeometryValidation, NonRigidPosesAreRejected) {
  Mat4 scaled = Mat4::Identity() * 2.0;
  scaled(3, 3) = 1;
  expect_invalid(validate_rigid_transform(scaled, "pose"), "not orthonormal");
  Mat4 reflected = Mat4::Identity();
  reflected(0, 0) = -1;
  expect_invalid(validate_rigid_transform(reflected, "pose"), "reflection");
  Mat4 projective = Mat4::Identity();
  projective(3, 0) = 0.1;
  expect_invalid(validate_rigid_transform(projective, "pose"), "last row");
}

TEST(GeometryValidation, BadCamerasAreRejected) {
  PinholeCamera cam = good_camera();
  cam.width = 0;
  expect_invalid(cam.validate(), "image size");
  cam = good_camera();
  cam.fx = -1;
  expect_invalid(cam.validate(), "focal");
  cam = good_camera();
  cam.cy = kNaN;
  expect_invalid(cam.validate(), "principal point");
}

TEST(GeometryValidation, ZeroSizeAndDegenerateGridsAreRejected) {
  auto projector = CameraProjector::create(good_camera(), Mat4::Identity(), Mat4::Identity());
  ASSERT_TRUE(projector.is_ok());
  BevGridSpec grid;
  grid.rows = 0;
  expect_invalid(compute_camera_hits(grid, *projector).status(), "positive size");
  expect_invalid(compute_camera_hits_brute_force(grid, *projector).status(), "positive size");
  grid = BevGridSpec{};
  grid.cols = -3;
  expect_invalid(grid.validate(), "positive size");
  grid = BevGridSpec{};
  grid.x_max = grid.x_min;
  expect_invalid(grid.validate(), "x_min < x_max");
  grid = BevGridSpec{};
  grid.z_max = 0.5;
  expect_invalid(grid.validate(), "z_max - z_min");
  grid = BevGridSpec{};
  grid.n_ref = 9;
  expect_invalid(grid.validate(), "n_ref");
  grid = BevGridSpec{};
  grid.y_min = kNaN;
  expect_invalid(grid.validate(), "not finite");
}

TEST(GeometryValidation, BadSamplerInputIsRejected) {
  sampling::FeatureMap map(8, 4, 4);
  expect_invalid(sampling::BilinearSampler::create(map.view(), -8).status(), "stride must be positive");
  expect_invalid(sampling::BilinearSampler::create(map.view(), 0).status(), "stride must be positive");
  sampling::FeatureMapView empty{map.data.data(), 8, 0, 4};
  expect_invalid(sampling::BilinearSampler::create(empty, 8).status(), "positive size");
  sampling::FeatureMapView null{nullptr, 8, 4, 4};
  expect_invalid(sampling::BilinearSampler::create(null, 8).status(), "no data");
}

TEST(GeometryValidation, NonFiniteSamplePointsGiveZeros) {
  sampling::FeatureMap map(2, 4, 4);
  std::fill(map.data.begin(), map.data.end(), 1.f);
  auto sampler = sampling::BilinearSampler::create(map.view(), 8);
  ASSERT_TRUE(sampler.is_ok());
  float out[2] = {7, 7};
  sampler->sample(kNaN, 3.0, out);
  EXPECT_EQ(out[0], 0.f);
  sampler->sample(1e300, -1e300, out);
  EXPECT_EQ(out[1], 0.f);
}

}  // namespace
}  // namespace actformer::geometry

// CameraProjector against OpenCV's cv::projectPoints as the oracle, on random
// rigs and points, including points behind the camera and on image borders.
// The oracle builds its own pose chain from the raw poses (OpenCV matrix
// arithmetic, OpenCV's inverse): camera_T_ego = (world_T_vehicle *
// vehicle_T_camera)^-1 * world_T_ego. It never asks the code under test.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/geometry/projection.h"

// OpenCV's Eigen bridge must come after Eigen.
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "tests/support/random_rig.h"

namespace actformer::geometry {
namespace {

struct OracleProjection {
  cv::Point2d pixel;
  double depth;
};

cv::Matx44d to_cv(const Mat4& m) {
  cv::Matx44d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m(r, c);
  }
  return out;
}

// The ego-to-camera transform from the raw poses, in OpenCV.
cv::Matx44d oracle_camera_T_ego(const testing::RandomRig& rig) {
  const cv::Matx44d world_T_camera = to_cv(rig.world_T_vehicle) * to_cv(rig.camera.vehicle_T_camera);
  return world_T_camera.inv(cv::DECOMP_LU) * to_cv(rig.world_T_ego);
}

// Depth from the rigid transform in OpenCV, pixels from cv::projectPoints.
std::vector<OracleProjection> oracle(const cv::Matx44d& camera_T_ego, const PinholeCamera& cam,
                                     const std::vector<cv::Point3d>& points) {
  const cv::Matx33d rotation = camera_T_ego.get_minor<3, 3>(0, 0);
  const cv::Vec3d translation(camera_T_ego(0, 3), camera_T_ego(1, 3), camera_T_ego(2, 3));
  cv::Vec3d rvec;
  cv::Rodrigues(rotation, rvec);
  const cv::Matx33d k(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(points, rvec, translation, k, cv::noArray(), pixels);
  std::vector<OracleProjection> out;
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Vec3d p = rotation * cv::Vec3d(points[i].x, points[i].y, points[i].z) + translation;
    out.push_back({pixels[i], p[2]});
  }
  return out;
}

TEST(Projection, MatchesOpenCvProjectPointsOnRandomRigs) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> coord(-60, 60), height(-1, 4);
  int valid = 0, behind = 0, outside = 0;
  for (int rig_index = 0; rig_index < 200; ++rig_index) {
    const testing::RandomRig rig = testing::make_random_rig(rng);
    auto projector = CameraProjector::create(rig.camera, rig.world_T_vehicle, rig.world_T_ego);
    ASSERT_TRUE(projector.is_ok()) << projector.status().to_string();
    std::vector<cv::Point3d> points;
    for (int i = 0; i < 200; ++i) points.emplace_back(coord(rng), coord(rng), height(rng));
    const auto expected = oracle(oracle_camera_T_ego(rig), rig.camera, points);
    for (size_t i = 0; i < points.size(); ++i) {
      const ProjectedPoint got = projector->project({points[i].x, points[i].y, points[i].z});
      const OracleProjection& want = expected[i];
      ASSERT_NEAR(got.depth, want.depth, 1e-9);
      const bool want_valid = want.depth > 1e-5 && want.pixel.x > 0 && want.pixel.x < rig.camera.width &&
                              want.pixel.y > 0 && want.pixel.y < rig.camera.height;
      ASSERT_EQ(got.valid, want_valid) << "point " << i << " rig " << rig_index;
      if (want.depth > 1e-5) {
        ASSERT_NEAR(got.u, want.pixel.x, 1e-6 * (1 + std::abs(want.pixel.x)));
        ASSERT_NEAR(got.v, want.pixel.y, 1e-6 * (1 + std::abs(want.pixel.y)));
      }
      valid += want_valid;
      behind += want.depth <= 0;
      outside += want.depth > 1e-5 && !want_valid;
    }
  }
  // The sample must exercise every branch, or the test proves little.
  EXPECT_GT(valid, 1000);
  EXPECT_GT(behind, 1000);
  EXPECT_GT(outside, 1000);
}

// A camera at the ego origin looking along ego +x, with values chosen so the
// border pixels are exact in binary: fx = 512, cx = 256, width = 512.
class BorderCase : public ::testing::Test {
 protected:
  void SetUp() override {
    cam_.width = 512;
    cam_.height = 256;
    cam_.fx = 512;
    cam_.fy = 512;
    cam_.cx = 256;
    cam_.cy = 128;
    cam_.vehicle_T_camera = camera_mount({0, 0, 0}, 0.0);
  }
  // Ego point whose camera coordinates are (x, y, z).
  ProjectedPoint project_camera_point(double x, double y, double z) {
    auto projector = CameraProjector::create(cam_, Mat4::Identity(), Mat4::Identity());
    EXPECT_TRUE(projector.is_ok());
    return projector->project({z, -x, -y});
  }
  PinholeCamera cam_;
};

TEST_F(BorderCase, LeftAndRightEdgesAreInvalid) {
  // u = 512 * (-1) / 2 + 256 = 0 exactly; u = 512 * 1 / 2 + 256 = 512 = width.
  EXPECT_EQ(project_camera_point(-1, 0, 2).u, 0.0);
  EXPECT_FALSE(project_camera_point(-1, 0, 2).valid);
  EXPECT_EQ(project_camera_point(1, 0, 2).u, 512.0);
  EXPECT_FALSE(project_camera_point(1, 0, 2).valid);
  EXPECT_TRUE(project_camera_point(-0.99, 0, 2).valid);
  EXPECT_TRUE(project_camera_point(0.99, 0, 2).valid);
}

TEST_F(BorderCase, TopAndBottomEdgesAreInvalid) {
  // v = 512 * (-0.5) / 2 + 128 = 0; v = 512 * 0.5 / 2 + 128 = 256 = height.
  EXPECT_FALSE(project_camera_point(0, -0.5, 2).valid);
  EXPECT_FALSE(project_camera_point(0, 0.5, 2).valid);
  EXPECT_TRUE(project_camera_point(0, 0.49, 2).valid);
}

TEST_F(BorderCase, DepthThreshold) {
  EXPECT_FALSE(project_camera_point(0, 0, 0).valid);
  EXPECT_FALSE(project_camera_point(0, 0, 1e-5).valid);  // strictly greater than 1e-5
  EXPECT_TRUE(project_camera_point(0, 0, 2e-5).valid);
  EXPECT_FALSE(project_camera_point(0, 0, -3).valid);  // behind: principal ray, would land mid-image
}

}  // namespace
}  // namespace actformer::geometry

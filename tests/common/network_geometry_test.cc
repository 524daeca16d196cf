// The network's geometry planes against an independent oracle: ground points
// of known position projected through the camera's own projection
// (geometry::project) must land on pixels whose ground-depth plane holds
// their camera depth; a pixel above the horizon holds the maximum.
#include <gtest/gtest.h>

#include "common/features/semantic_layout.h"
#include "common/geometry/pinhole_camera.h"
#include "common/geometry/rigid_transform.h"
#include "common/vehicle/network_geometry.h"

namespace actformer::vehicle {
namespace {

geometry::PinholeCamera pitched_camera(double height_m, double pitch_down_rad, double yaw_rad) {
  geometry::PinholeCamera camera;
  camera.width = 160;
  camera.height = 90;
  camera.fx = camera.fy = 80;
  camera.cx = 80;
  camera.cy = 45;
  camera.vehicle_T_camera = geometry::camera_mount({0.5, -0.2, height_m}, yaw_rad, pitch_down_rad);
  return camera;
}

TEST(NetworkGeometry, GroundDepthIsTheDepthOfTheGroundPointSeen) {
  const geometry::PinholeCamera camera = pitched_camera(1.7, 0.05, 0.6);
  const NetworkGeometry g{.rays = true, .ground_depth = true};
  const std::vector<float> planes = network_geometry(camera, camera.width, camera.height, g);
  ASSERT_EQ(planes.size(), 3u * camera.width * camera.height);
  const geometry::Mat4 camera_T_vehicle = geometry::inverse_rigid(camera.vehicle_T_camera);
  int checked = 0;
  for (double gx = -40; gx <= 40; gx += 1.5) {
    for (double gy = -40; gy <= 40; gy += 1.5) {
      const Eigen::Vector3d ground(gx, gy, 0);  // a point of the vehicle's ground plane
      const Eigen::Vector4d in_camera = camera_T_vehicle * ground.homogeneous();
      const double u = camera.fx * in_camera.x() / in_camera.z() + camera.cx, v = camera.fy * in_camera.y() / in_camera.z() + camera.cy;
      if (in_camera.z() < 1.0 || u < 0 || v < 0) continue;
      const int x = static_cast<int>(u), y = static_cast<int>(v);
      if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) continue;
      // The ray through the pixel centre meets the ground a little away from `ground`: the oracle is the same
      // intersection done on the point's own depth scaled along that ray.
      const Eigen::Vector3d ray((x + 0.5 - camera.cx) / camera.fx, (y + 0.5 - camera.cy) / camera.fy, 1);
      const Eigen::Vector3d ray_vehicle = camera.vehicle_T_camera.topLeftCorner<3, 3>() * ray;
      const double expected = camera.vehicle_T_camera(2, 3) / -ray_vehicle.z();
      const std::size_t at = static_cast<std::size_t>(y) * camera.width + x;
      EXPECT_NEAR(planes[2 * camera.width * camera.height + at] * features::kDepthScale, std::min(expected, 100.0), 1e-3);
      // And that intersection is the ground point within what the rounding to a pixel centre (at most
      // 0.71 px) moves it: dz = z^2 dv / (fy h).
      EXPECT_NEAR(expected, in_camera.z(), 0.75 * in_camera.z() * in_camera.z() / (camera.fy * 1.7) + 0.05) << gx << " " << gy;
      EXPECT_NEAR(planes[at], ray.x(), 1e-6);
      EXPECT_NEAR(planes[camera.width * camera.height + at], ray.y(), 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(NetworkGeometry, AboveTheHorizonIsTheMaximumDepth) {
  const geometry::PinholeCamera camera = pitched_camera(1.7, 0.0, 0.0);
  const std::vector<float> planes = network_geometry(camera, camera.width, camera.height, {.ground_depth = true});
  ASSERT_EQ(planes.size(), static_cast<std::size_t>(camera.width) * camera.height);
  for (int x = 0; x < camera.width; x += 7) {
    EXPECT_FLOAT_EQ(planes[x], features::kMaxSurfaceDepth / features::kDepthScale);                 // top row: sky
    const float bottom = planes[static_cast<std::size_t>(camera.height - 1) * camera.width + x] * features::kDepthScale;
    EXPECT_NEAR(bottom, 1.7 / ((camera.height - 0.5 - camera.cy) / camera.fy), 1e-3);  // level camera: h / ray_y
  }
}

TEST(NetworkGeometry, ScalesTheIntrinsicsToTheNetworkInput) {
  const geometry::PinholeCamera camera = pitched_camera(1.7, 0.0, 0.0);
  const std::vector<float> full = network_geometry(camera, camera.width, camera.height, {.rays = true});
  const std::vector<float> half = network_geometry(camera, camera.width / 2, camera.height / 2, {.rays = true});
  // Pixel (x, y) of the half-size input spans pixels 2x, 2x + 1 of the full one: its ray is their mean.
  const int w = camera.width, hw = camera.width / 2;
  for (int y = 0; y < camera.height / 2; y += 5) {
    for (int x = 0; x < hw; x += 9) {
      const float mean = 0.5f * (full[static_cast<std::size_t>(2 * y) * w + 2 * x] + full[static_cast<std::size_t>(2 * y) * w + 2 * x + 1]);
      EXPECT_NEAR(half[static_cast<std::size_t>(y) * hw + x], mean, 1e-5);
    }
  }
}

}  // namespace
}  // namespace actformer::vehicle

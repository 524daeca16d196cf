// The renderer against analytic oracles: instance masks against the
// cv::projectPoints projection of the box corners, depth on the ground plane
// against the ray-plane distance, and occlusion by a building.

#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_harness/render/scene_renderer.h"

namespace actformer::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

geometry::PinholeCamera test_camera(int width = 800, int height = 450, double fov_deg = 70) {
  geometry::PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = geometry::focal_for_fov(fov_deg * kPi / 180, width);
  cam.cx = width / 2.0;
  cam.cy = height / 2.0;
  return cam;
}

// A world-frame camera at `position` looking along yaw, pitched down.
geometry::Mat4 world_T_camera(const Eigen::Vector3d& position, double yaw, double pitch_down = 0) {
  return geometry::camera_mount(position, yaw, pitch_down);
}

Town ground_only() {
  Town town;
  town.ground.push_back({{Eigen::Vector2d(-500, -500), Eigen::Vector2d(500, -500), Eigen::Vector2d(500, 500),
                          Eigen::Vector2d(-500, 500)},
                         Surface::kRoad});
  return town;
}

cv::Rect mask_bounds(const cv::Mat& instance, int32_t id) {
  cv::Mat mask = instance == id;
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  return points.empty() ? cv::Rect() : cv::boundingRect(points);
}

TEST(Renderer, InstanceMaskBoundsMatchProjectedCorners) {
  const Town town = ground_only();
  const SceneRenderer renderer(town);
  const geometry::PinholeCamera cam = test_camera();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ActorBox box;
    box.id = 7;
    box.size = {1 + 4 * unit(rng), 0.6 + 2 * unit(rng), 0.8 + 2 * unit(rng)};
    box.center = {8 + 30 * unit(rng), -6 + 12 * unit(rng), 0.5 * box.size.z()};
    box.yaw = 2 * kPi * unit(rng);
    const geometry::Mat4 pose = world_T_camera({0, 0, 1.5 + unit(rng)}, 0.2 * (unit(rng) - 0.5), 0.1 * unit(rng));
    CameraBuffers out;
    renderer.render(cam, pose, {box}, std::nullopt, out);

    // Oracle: the 8 corners through cv::projectPoints.
    const Eigen::Matrix3d yaw = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<cv::Point3d> corners;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
      const Eigen::Vector3d c = box.center + yaw * s.cwiseProduct(box.size);
      corners.emplace_back(c.x(), c.y(), c.z());
    }
    const geometry::Mat4 camera_T_world = geometry::inverse_rigid(pose);
    cv::Matx33d r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r(i, j) = camera_T_world(i, j);
    }
    cv::Vec3d rvec, tvec(camera_T_world(0, 3), camera_T_world(1, 3), camera_T_world(2, 3));
    cv::Rodrigues(r, rvec);
    std::vector<cv::Point2d> pixels;
    cv::projectPoints(corners, rvec, tvec, cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::noArray(), pixels);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& p : pixels) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    if (x0 < 1 || y0 < 1 || x1 > cam.width - 1 || y1 > cam.height - 1) continue;  // partly outside: skip
    const cv::Rect mask = mask_bounds(out.instance, actor_instance(box.id));
    ASSERT_FALSE(mask.empty()) << "trial " << trial;
    // The mask's rectangle in continuous pixel coordinates (pixel x spans [x, x + 1)).
    EXPECT_NEAR(mask.x, x0, 1.0) << "trial " << trial;
    EXPECT_NEAR(mask.y, y0, 1.0) << "trial " << trial;
    EXPECT_NEAR(mask.x + mask.width, x1, 1.0) << "trial " << trial;
    EXPECT_NEAR(mask.y + mask.height, y1, 1.0) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

TEST(Renderer, GroundDepthEqualsRayPlaneDistance) {
  const Town town = ground_only();
  const SceneRenderer renderer(town);
  const geometry::PinholeCamera cam = test_camera(320, 180, 90);
  const double height = 1.7;
  const geometry::Mat4 pose = world_T_camera({3, -2, height}, 0.4, 0.15);
  CameraBuffers out;
  renderer.render(cam, pose, {}, std::nullopt, out);
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  int checked = 0;
  double worst = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray = r * Eigen::Vector3d((u + 0.5 - cam.cx) / cam.fx, (v + 0.5 - cam.cy) / cam.fy, 1.0);
      const float depth = out.depth.at<float>(v, u);
      if (ray.z() >= -1e-3) {
        EXPECT_TRUE(std::isinf(depth)) << "sky pixel (" << u << ", " << v << ") has depth " << depth;
        continue;
      }
      const double expected = height / -ray.z();  // ray has camera-z 1, so t is the camera depth
      if (expected > 400) continue;                // beyond the ground patch
      worst = std::max(worst, std::abs(depth - expected) / expected);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_LT(worst, 1e-5);
}

TEST(Renderer, PedestrianBehindBuildingIsHiddenFromOneCameraOnly) {
  Town town = ground_only();
  town.buildings.push_back({Eigen::Vector2d(20, 0), Eigen::Vector2d(4, 12), 10.0});
  const SceneRenderer renderer(town);
  ActorBox pedestrian;
  pedestrian.id = 3;
  pedestrian.actor_class = ActorClass::kPedestrian;
  pedestrian.size = {0.6, 0.6, 1.75};
  pedestrian.center = {30, 0, 0.875};
  const geometry::PinholeCamera cam = test_camera();
  CameraBuffers blocked, clear;
  renderer.render(cam, world_T_camera({0, 0, 1.6}, 0.0), {pedestrian}, std::nullopt, blocked);
  renderer.render(cam, world_T_camera({30, -25, 1.6}, kPi / 2), {pedestrian}, std::nullopt, clear);
  const int32_t id = actor_instance(pedestrian.id);
  EXPECT_EQ(cv::countNonZero(blocked.instance == id), 0);
  EXPECT_GT(cv::countNonZero(blocked.instance == kBuildingInstanceBase), 1000) << "the building is what the camera sees";
  EXPECT_GT(cv::countNonZero(clear.instance == id), 50);
}

TEST(Renderer, HiddenActorIsNotDrawn) {
  const Town town = ground_only();
  const SceneRenderer renderer(town);
  ActorBox own;
  own.id = 0;
  own.size = {4.5, 1.9, 1.6};
  own.center = {0, 0, 0.8};
  CameraBuffers out;
  // The camera sits on the car's roof line, looking forward.
  renderer.render(test_camera(), world_T_camera({1.0, 0, 1.6}, 0.0), {own}, own.id, out);
  EXPECT_EQ(cv::countNonZero(out.instance == actor_instance(own.id)), 0);
}

}  // namespace
}  // namespace actformer::sim

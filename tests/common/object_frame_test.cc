// The ray frame of a learned model's object attributes
// (common/features/object_frame.h), against an independent oracle: the ray
// of an image point is checked against OpenCV's projectPoints, and an
// object on a pixel's ray has no offset from it. A heading is an axis. The
// two maps undo each other (a heading up to its sign) and leave every
// other channel alone; a model names its frame, its
// digest covers it, and a simulated model may not claim the ray frame.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "common/features/feature_model.h"
#include "common/features/object_frame.h"
#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

geometry::PinholeCamera test_camera() {
  geometry::PinholeCamera camera;
  camera.width = 400;
  camera.height = 225;
  camera.fx = 280.5;
  camera.fy = 281.0;
  camera.cx = 199.0;
  camera.cy = 113.5;
  return camera;
}

// Image point of a camera-frame point, by OpenCV.
Eigen::Vector2d opencv_pixel(const geometry::PinholeCamera& c, const cv::Point3d& point) {
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(std::vector<cv::Point3d>{point}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, cv::noArray(), pixels);
  return {pixels[0].x, pixels[0].y};
}

// An object's camera-frame vector: objectness o, centre (metres), heading.
std::vector<float> object(float o, const Eigen::Vector3d& centre, const Eigen::Vector3d& heading) {
  std::vector<float> s(kSemanticChannels, 0.f);
  s[kObjCar] = o;
  s[kSurfaceDepth] = static_cast<float>(centre.z() - 1) / kDepthScale;
  for (int k = 0; k < 3; ++k) {
    s[kCenterX + k] = o * static_cast<float>(centre[k] / kPositionScale);
    s[kHeadingX + k] = o * static_cast<float>(heading[k]);
  }
  s[kLength] = o * 0.45f;
  s[kWidth] = o * 0.19f;
  s[kHeight] = o * 0.16f;
  s[kVisibility] = o * 0.8f;
  s[kBias] = 1.f;
  return s;
}

TEST(ObjectFrame, TheRayOfAnImagePointIsOpenCvsProjection) {
  const geometry::PinholeCamera camera = test_camera();
  for (const cv::Point3d p : {cv::Point3d(3.0, 0.7, 20.0), cv::Point3d(-8.5, -1.2, 11.0), cv::Point3d(0.0, 0.0, 5.0)}) {
    const Eigen::Vector2d ray = ray_of(camera, opencv_pixel(camera, p));
    EXPECT_NEAR(ray.x(), p.x / p.z, 1e-9);
    EXPECT_NEAR(ray.y(), p.y / p.z, 1e-9);
  }
}

TEST(ObjectFrame, AnObjectOnThePixelsRayHasNoOffsetAndItsHeadingAlongTheRayIsForward) {
  const Eigen::Vector3d centre(6.0, 0.9, 18.0);
  const Eigen::Vector3d along_ray = centre.normalized();
  std::vector<float> s = object(0.7f, centre, along_ray);
  camera_to_ray_frame(s.data(), centre.x() / centre.z(), centre.y() / centre.z());
  EXPECT_NEAR(s[kCenterX], 0.f, 1e-6);
  EXPECT_NEAR(s[kCenterY], 0.f, 1e-6);
  EXPECT_NEAR(s[kCenterZ], 0.7f * 18.0f / kPositionScale, 1e-6);
  EXPECT_NEAR(s[kHeadingX], 0.f, 1e-6);
  EXPECT_NEAR(s[kHeadingZ] * s[kHeadingZ] + s[kHeadingY] * s[kHeadingY], 0.49f, 1e-5);
}

TEST(ObjectFrame, BesideTheRayTheOffsetIsInMetresAtTheCentresDepth) {
  // A pixel whose ray passes 1.5 m left of the centre, at the centre's depth.
  const Eigen::Vector3d centre(4.0, 0.8, 20.0);
  std::vector<float> s = object(1.f, centre, Eigen::Vector3d::UnitX());
  camera_to_ray_frame(s.data(), (centre.x() - 1.5) / centre.z(), centre.y() / centre.z());
  EXPECT_NEAR(s[kCenterX] * kPositionScale, 1.5f, 1e-5);
  EXPECT_NEAR(s[kCenterY], 0.f, 1e-6);
}

TEST(ObjectFrame, AHeadingAndItsOppositeAreOneAxis) {
  const double u = 0.3, v = 0.05;
  std::vector<float> front = object(0.8f, {2, 0.5, 12}, Eigen::Vector3d(0.8, 0, 0.6));
  std::vector<float> back = object(0.8f, {2, 0.5, 12}, Eigen::Vector3d(-0.8, 0, -0.6));
  std::vector<float> across = object(0.8f, {2, 0.5, 12}, Eigen::Vector3d(0.6, 0, -0.8));
  for (auto* s : {&front, &back, &across}) camera_to_ray_frame(s->data(), u, v);
  EXPECT_NEAR(front[kHeadingX], back[kHeadingX], 1e-6);
  EXPECT_NEAR(front[kHeadingZ], back[kHeadingZ], 1e-6);
  // A quarter turn is the opposite axis: the doubled angle turns by pi.
  EXPECT_NEAR(across[kHeadingX], -front[kHeadingX], 1e-5);
  EXPECT_NEAR(across[kHeadingZ], -front[kHeadingZ], 1e-5);
}

TEST(ObjectFrame, TheTwoMapsUndoEachOtherAndLeaveTheOtherChannelsAlone) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(-1.f, 1.f);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<float> s(kSemanticChannels);
    for (float& x : s) x = value(rng);
    const double u = value(rng), v = 0.5 * value(rng);
    std::vector<float> ray = s;
    camera_to_ray_frame(ray.data(), u, v);
    for (int c : {kObjCar, kObjTruck, kObjPedestrian, kObjCyclist, kSurfaceDepth, kCenterZ, kHeadingY, kLength, kWidth, kHeight, kVisibility, kBias}) {
      EXPECT_EQ(ray[c], s[c]) << "channel " << c;
    }
    std::vector<float> back = ray;
    ray_to_camera_frame(back.data(), u, v);
    for (int c = 0; c < kSemanticChannels; ++c) {
      if (c == kHeadingX || c == kHeadingZ) continue;
      EXPECT_NEAR(back[c], s[c], 1e-5) << "channel " << c;
    }
    // The heading comes back as its axis: the same direction or its opposite.
    const float sign = back[kHeadingX] * s[kHeadingX] + back[kHeadingZ] * s[kHeadingZ] >= 0 ? 1.f : -1.f;
    EXPECT_NEAR(sign * back[kHeadingX], s[kHeadingX], 1e-5);
    EXPECT_NEAR(sign * back[kHeadingZ], s[kHeadingZ], 1e-5);
  }
}

TEST(ObjectFrame, SamplesDecodedInTheRayFrameComeBackAtTheirImagePoints) {
  const geometry::PinholeCamera camera = test_camera();
  const Eigen::Vector3d centre(-5.0, 0.6, 16.0);
  const std::vector<Eigen::Vector2d> points = {opencv_pixel(camera, {-6.0, 0.2, 15.0}), opencv_pixel(camera, {-4.2, 1.0, 17.5})};
  std::vector<float> semantic;
  for (const Eigen::Vector2d& p : points) {
    std::vector<float> s = object(0.6f, centre, Eigen::Vector3d(0.6, 0, 0.8));
    const Eigen::Vector2d ray = ray_of(camera, p);
    camera_to_ray_frame(s.data(), ray.x(), ray.y());
    semantic.insert(semantic.end(), s.begin(), s.end());
  }
  std::vector<float> unchanged = semantic;
  to_camera_frame(config::OBJECT_FRAME_CAMERA, camera, points, unchanged);
  EXPECT_EQ(unchanged, semantic);
  to_camera_frame(config::OBJECT_FRAME_RAY, camera, points, semantic);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const float* s = &semantic[p * kSemanticChannels];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s[kCenterX + k] / 0.6f * kPositionScale, centre[k], 1e-4) << "point " << p;
    const float sign = s[kHeadingZ] >= 0 ? 1.f : -1.f;  // an axis: either direction
    EXPECT_NEAR(sign * s[kHeadingX] / 0.6f, 0.6f, 1e-5);
    EXPECT_NEAR(sign * s[kHeadingZ] / 0.6f, 0.8f, 1e-5);
  }
}

TEST(ObjectFrame, AModelNamesItsFrameAndItsDigestCoversIt) {
  config::FeatureModel learned;
  learned.set_name("ray_test");
  learned.set_channels(2);
  for (int i = 0; i < 2 * kSemanticChannels; ++i) learned.add_decoder(0.01f * static_cast<float>(i));
  auto unset = make_feature_model(learned, "test");
  learned.set_object_frame(config::OBJECT_FRAME_CAMERA);
  auto camera = make_feature_model(learned, "test");
  learned.set_object_frame(config::OBJECT_FRAME_RAY);
  auto ray = make_feature_model(learned, "test");
  ASSERT_TRUE(unset.is_ok() && camera.is_ok() && ray.is_ok()) << ray.status().message();
  EXPECT_EQ(unset->digest, camera->digest) << "the camera frame is the default: models that do not name a frame keep their digest";
  EXPECT_NE(ray->digest, camera->digest);

  config::FeatureModel simulated;
  simulated.set_object_frame(config::OBJECT_FRAME_RAY);
  auto refused = make_feature_model(simulated, "sim.pbtxt");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("object_frame"), std::string::npos) << refused.status().message();
}

}  // namespace
}  // namespace actformer::features

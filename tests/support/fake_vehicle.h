#pragma once
// A vehicle with no world and no ground truth, for unit tests of node
// logic: a fixed pose, a six-camera ring rig (70 degree FOV, 60 degrees
// apart), and semantic feature maps from a seeded pattern, so the same
// (vehicle, frame) always gives the same features. capture() fails on
// demand.

#include <cmath>
#include <random>

#include "common/features/feature_model.h"
#include "common/features/semantic_layout.h"
#include "common/geometry/pinhole_camera.h"
#include "common/sampling/pillar_samples.h"
#include "common/vehicle/sensor_source.h"

namespace actformer::testing {

inline geometry::Mat4 pose_at(double x, double y, double yaw) {
  geometry::Mat4 m = geometry::Mat4::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m(0, 3) = x;
  m(1, 3) = y;
  return m;
}

inline std::vector<geometry::PinholeCamera> ring_rig(int width, int height) {
  std::vector<geometry::PinholeCamera> rig;
  for (int i = 0; i < 6; ++i) {
    geometry::PinholeCamera cam;
    cam.width = width;
    cam.height = height;
    cam.fx = cam.fy = geometry::focal_for_fov(70.0 * M_PI / 180.0, width);
    cam.cx = 0.5 * width;
    cam.cy = 0.5 * height;
    cam.vehicle_T_camera = geometry::camera_mount({0.5, 0, 1.6}, i * M_PI / 3, 0);
    rig.push_back(cam);
  }
  return rig;
}

class FakeSensors final : public vehicle::SensorSource {
 public:
  FakeSensors(uint32_t vehicle, geometry::Mat4 world_T_vehicle, features::FeatureModel model, int width = 160, int height = 96)
      : vehicle_(vehicle), world_T_vehicle_(world_T_vehicle), model_(std::move(model)), rig_(ring_rig(width, height)) {}

  Result<vehicle::FrameFeatures> capture(const vehicle::FrameTick& tick) override {
    ++captures;
    if (fail) return Status::not_found("fake sensors told to fail");
    vehicle::FrameFeatures frame;
    frame.frame_id = tick.frame_id;
    frame.capture_stamp_ns = tick.stamp_ns;
    frame.world_T_vehicle = world_T_vehicle_;
    std::mt19937 rng(static_cast<uint32_t>(vehicle_ * 7919 + tick.frame_id));
    std::uniform_real_distribution<float> unit(0.f, 1.f);
    for (std::size_t i = 0; i < rig_.size(); ++i) {
      vehicle::CameraFeatures cam;
      cam.camera_id = static_cast<uint32_t>(i);
      cam.name = "CAM_" + std::to_string(i);
      cam.camera = rig_[i];
      cam.stride = model_.stride();
      const sampling::FeatureGridShape shape = sampling::feature_grid_for(cam.camera.width, cam.camera.height, cam.stride);
      cam.map = sampling::FeatureMap(features::kSemanticChannels, shape.height, shape.width);
      for (std::size_t p = 0; p < cam.map.data.size(); ++p) cam.map.data[p] = 0.1f * unit(rng);
      for (int y = 0; y < shape.height; ++y) {
        for (int x = 0; x < shape.width; ++x) {
          cam.map.pixel(x, y)[features::kBias] = 1.f;
          cam.map.pixel(x, y)[features::kSurfaceDepth] = 30.f / features::kDepthScale;
        }
      }
      cam.embedding = model_.embedding;
      cam.map_projection = model_.projected_embedding;
      frame.cameras.push_back(std::move(cam));
    }
    return frame;
  }

  int captures = 0;
  bool fail = false;

 private:
  uint32_t vehicle_;
  geometry::Mat4 world_T_vehicle_;
  features::FeatureModel model_;
  std::vector<geometry::PinholeCamera> rig_;
};

}  // namespace actformer::testing

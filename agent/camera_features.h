#pragma once
// One camera's backbone output for one frame. The map holds either the C
// served channels directly (embedding null) or the semantic channels, in
// which case the served feature of any sample is embedding * sample: the
// embedding is linear, so embedding after bilinear sampling equals sampling
// an embedded map, at 1/16 of the memory.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/geometry/pinhole_camera.h"
#include "common/sampling/feature_map.h"

namespace actformer::agent {

struct CameraFeatures {
  uint32_t camera_id = 0;
  geometry::PinholeCamera camera;
  int stride = 8;
  sampling::FeatureMap map;
  std::shared_ptr<const Eigen::MatrixXf> embedding;  // C x map.channels, or null

  int served_channels() const { return embedding ? static_cast<int>(embedding->rows()) : map.channels; }
  // Served features of n map-space vectors (n x map.channels, vector-major) into n x served_channels().
  std::vector<float> serve(const std::vector<float>& map_vectors, std::size_t n) const;
};

// The features of all cameras of one frame, and the pose they were taken at.
struct FrameFeatures {
  uint64_t frame_id = 0;
  uint64_t capture_stamp_ns = 0;
  Eigen::Matrix4d world_T_vehicle = Eigen::Matrix4d::Identity();
  std::vector<CameraFeatures> cameras;
};

}  // namespace actformer::agent

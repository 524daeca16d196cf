#pragma once
// The feature frame of one vehicle: per camera, the backbone's feature map,
// the camera's calibration and name; for the frame, its id, capture stamp
// and the vehicle's pose. This is what a node sees of its sensors, whatever
// produced it (a simulator, camera images and a network, a replay).
//
// A camera's map holds either the C served channels directly (embedding
// null) or semantic channels, in which case the served feature of a sample
// is embedding * sample: the embedding is linear, so embedding after
// bilinear sampling equals sampling an embedded map, at 1/16 of the memory.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/geometry/pinhole_camera.h"
#include "common/sampling/feature_map.h"

namespace actformer::vehicle {

struct CameraFeatures {
  uint32_t camera_id = 0;
  std::string name;
  geometry::PinholeCamera camera;  // vehicle_T_camera is the mount
  int stride = 8;
  sampling::FeatureMap map;
  std::shared_ptr<const Eigen::MatrixXf> embedding;  // C x map.channels, or null
  // CODEC_PROJECTED: k x map.channels, the feature model's projection as it
  // applies to this map's vectors (P E for a semantic map, P for one of
  // served channels); null: the codec is not offered.
  std::shared_ptr<const Eigen::MatrixXf> map_projection;
  // The camera's BGR image of this frame (shared, not copied), when the
  // source was asked to keep images (SensorSource::keep_images); empty
  // otherwise. For recordings and viewers only: it is never served.
  cv::Mat image;

  int served_channels() const { return embedding ? static_cast<int>(embedding->rows()) : map.channels; }
  // Served features of n map-space vectors (n x map.channels, vector-major) into n x served_channels().
  std::vector<float> serve(const std::vector<float>& map_vectors, std::size_t n) const;
};

// How long producing a frame took (milliseconds; 0 where a source does not
// tell): making the images and running the backbone on them.
struct CaptureTiming {
  double render_ms = 0, backbone_ms = 0;
};

// The features of all cameras of one frame, and the pose they were taken at.
struct FrameFeatures {
  uint64_t frame_id = 0;
  uint64_t capture_stamp_ns = 0;
  Eigen::Matrix4d world_T_vehicle = Eigen::Matrix4d::Identity();
  std::vector<CameraFeatures> cameras;
  CaptureTiming timing;
};

}  // namespace actformer::vehicle

#pragma once
// Writes one scenario in OPV2V's layout, as OpenCOOD opens it:
// <root>/<split>/<scenario>/<cav_id>/%06d.yaml and %06d_camera<i>.png (PNG,
// OPV2V's own format, so exports are lossless). Each file holds the cav's
// true_ego_pos and predicted_ego_pos (the vehicle), lidar_pose (a lidar
// frame `lidar_height` above the vehicle origin; no point cloud is
// written), camera<i> {cords, intrinsic, extrinsic = cords^-1 * lidar, as
// OpenCDA's dumper computes it}, ego_speed (km/h), and vehicles: every box
// but the cav's own (RecordedBox::instance must be the vehicle id, an
// integer; a cav's own id is its cav_id), location on the ground under the
// box centre, center its height, angle [0, yaw, 0], extent the half sizes,
// speed km/h. Everything in CARLA's left-handed degrees (carla_math.h).
// Only vehicles are written (OPV2V annotates no pedestrians or cyclists).

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "common/vehicle/camera_source.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

struct CavCapture {
  uint32_t cav_id = 0;
  const vehicle::CameraFrame* frame = nullptr;
  double speed_mps = 0;
};

class Opv2vWriter {
 public:
  Opv2vWriter(std::string root, std::string split, std::string scenario, double lidar_height = 1.9);
  // One frame of every cav, file index `index` (OPV2V's step by 2).
  Status add_frame(uint64_t index, const std::vector<CavCapture>& cavs, const std::vector<RecordedBox>& boxes);

 private:
  std::string folder_;
  double lidar_height_;
};

}  // namespace actformer::datasets

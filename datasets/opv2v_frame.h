#pragma once
// One OPV2V frame of one connected vehicle (cav): the YAML file
// <split>/<scenario>/<cav_id>/%06d.yaml that OpenCDA's data dumper writes,
// parsed and checked, still in CARLA's conventions (carla_math.h). Read:
//   true_ego_pos, lidar_pose   [x, y, z, roll, yaw, pitch], metres, degrees
//   camera0, camera1, ...      {cords: pose, intrinsic: 3 x 3, extrinsic: 4 x 4 lidar -> camera}
//   vehicles                   {id: {location, center, angle: [roll, yaw, pitch], extent: half sizes, speed}}
// (ego_speed, predicted_ego_pos, plan_trajectory and anything else are
// ignored). Cameras are camera0.. up to the first missing index; at least
// camera0 must be there. Every number must be finite; the extrinsic must be
// rigid; extents positive. Errors name the file and the field.
//
// Not read: V2V4Real's lidar_pose as a 4 x 4 matrix under PyYAML Python
// tags (a safe loader refuses the tags; so does this one).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"
#include "datasets/carla_math.h"

namespace actformer::datasets {

struct Opv2vCamera {
  CarlaPose cords{};                                     // the camera's UE4 frame in the world
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Identity();
  geometry::Mat4 extrinsic = geometry::Mat4::Identity(); // lidar -> camera (UE4 axes)
};

struct Opv2vVehicle {
  std::string id;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  // actor location, world
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // box centre offset, added in the world (as OpenCOOD does)
  Eigen::Vector3d angle = Eigen::Vector3d::Zero();     // roll, yaw, pitch, degrees, world
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();    // half length, half width, half height
  double speed = 0;
};

struct Opv2vCavFrame {
  CarlaPose true_ego_pos{};
  CarlaPose lidar_pose{};
  std::vector<Opv2vCamera> cameras;
  std::vector<Opv2vVehicle> vehicles;
};

// Parses the text of one frame file; `file` names it in errors.
Result<Opv2vCavFrame> parse_opv2v_frame(const std::string& text, const std::string& file);

}  // namespace actformer::datasets

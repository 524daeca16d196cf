#pragma once
// The nuScenes tables V2X-Sim 2.0 stores in its version folder, parsed into
// typed rows and checked: every field the readers use has its type, every
// number is finite, every quaternion is a unit one, every foreign token
// names a row of its table (a dangling token is refused with the file, the
// row and the field). Rotations and translations are converted to Mat4
// here, once (nuscenes_math.h). The tables read: scene, sample,
// sample_data, ego_pose, calibrated_sensor, sensor, sample_annotation,
// instance, category, log, map, attribute, visibility (all must exist).
// Fields not listed below are ignored (num_lidar_pts, descriptions, ...).

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::datasets {

struct NuscenesScene {
  std::string token, name, log_token, first_sample_token;
  int64_t nbr_samples = 0;
};
struct NuscenesSample {
  std::string token, scene_token, prev, next;
  int64_t timestamp = 0;
};
struct NuscenesSampleData {
  std::string token, sample_token, ego_pose_token, calibrated_sensor_token, filename, fileformat;
  int64_t width = 0, height = 0, timestamp = 0;
  bool is_key_frame = false;
};
struct NuscenesEgoPose {
  std::string token;
  geometry::Mat4 global_T_ego = geometry::Mat4::Identity();
};
struct NuscenesCalibratedSensor {
  std::string token, sensor_token;
  geometry::Mat4 ego_T_sensor = geometry::Mat4::Identity();
  bool has_intrinsic = false;
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Zero();
};
struct NuscenesSensor {
  std::string token, channel, modality;
};
struct NuscenesAnnotation {
  std::string token, sample_token, instance_token;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_wlh = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};
struct NuscenesInstance {
  std::string token, category_token;
};
struct NuscenesCategory {
  std::string token, name;
};

// A table by name ("sample_data") -> its JSON text; not_found when the file is absent.
using TableReader = std::function<Result<std::string>(const std::string& table)>;

struct NuscenesTables {
  std::vector<NuscenesScene> scenes;
  std::vector<NuscenesSample> samples;
  std::vector<NuscenesSampleData> sample_data;
  std::vector<NuscenesEgoPose> ego_poses;
  std::vector<NuscenesCalibratedSensor> calibrated_sensors;
  std::vector<NuscenesSensor> sensors;
  std::vector<NuscenesAnnotation> annotations;
  std::vector<NuscenesInstance> instances;
  std::vector<NuscenesCategory> categories;
  // token -> row index, per table.
  std::unordered_map<std::string, std::size_t> sample_by_token, ego_pose_by_token, calibrated_by_token, sensor_by_token,
      instance_by_token, category_by_token;

  // Reads and checks every table; `folder` ("<root>/v2.0-mini") names the files in errors.
  static Result<NuscenesTables> parse(const TableReader& read, const std::string& folder);
};

// The table names, in the order parse() reads them.
const std::vector<std::string>& nuscenes_table_names();

}  // namespace actformer::datasets

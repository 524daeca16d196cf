#pragma once
// Writes one scene in V2X-Sim 2.0's layout, as its devkit (the nuScenes
// devkit) opens it: the images under <root>/sweeps/<CHANNEL>/
// scene_<n>_<6 digits>.<jpg|png>, and the thirteen tables in
// <root>/<version>/ (nuscenes_tables.h). Every camera frame is a key frame
// of the sample of its time step; agent a's channels are <camera
// name>_id_<a> (agents 1..N; no road-side unit is written); timestamps are
// the file indices; the map row has log_tokens; rotations are w, x, y, z
// quaternions, annotation sizes w, l, h. Tokens are 32 hex digits derived
// from what the row is, so the same export writes the same tables.
// Not written: LiDAR, maps (the map row names no file), visibility and
// attributes of annotations (empty), num_lidar_pts (0).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "common/vehicle/camera_source.h"
#include "datasets/image_file.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

struct AgentCapture {
  uint32_t agent = 0;  // 1..N
  const vehicle::CameraFrame* frame = nullptr;
};

class V2xSimWriter {
 public:
  V2xSimWriter(std::string root, std::string version, int scene_number, ImageEncoding encoding, std::string location = "actformer-sim");

  // One time step: `index` names the files and is the timestamp; each
  // agent's images are written now, its poses and calibration kept for the
  // tables; `boxes` (world frame) become the sample's annotations, tied
  // across samples by RecordedBox::instance.
  Status add_sample(uint64_t index, const std::vector<AgentCapture>& agents, const std::vector<RecordedBox>& boxes);
  // Writes the tables (once, after the last sample).
  Status finish();

 private:
  std::string channel_token(const std::string& channel);
  std::string calibrated_token(const std::string& channel, const geometry::PinholeCamera& camera);

  std::string root_, version_, scene_name_;
  ImageEncoding encoding_;
  std::string log_token_, scene_token_;
  nlohmann::json samples_ = nlohmann::json::array(), sample_data_ = nlohmann::json::array(), ego_poses_ = nlohmann::json::array(),
                 calibrated_ = nlohmann::json::array(), sensors_ = nlohmann::json::array(), annotations_ = nlohmann::json::array(),
                 instances_ = nlohmann::json::array(), logs_ = nlohmann::json::array();
  std::map<std::string, std::size_t> last_data_of_channel_, last_annotation_of_instance_, instance_row_;
  std::map<std::string, std::string> sensor_of_channel_, calibrated_of_key_;
};

// 32 hex digits for `what` ("sample/scene_1/5"), the same every run.
std::string nuscenes_token(const std::string& what);

}  // namespace actformer::datasets

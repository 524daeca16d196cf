#include "datasets/v2x_sim_writer.h"

#include <cstdio>
#include <cstring>

#include "datasets/nuscenes_math.h"
#include "datasets/nuscenes_tables.h"
#include "datasets/text_file.h"

namespace actformer::datasets {
namespace {

// FNV-1a from `seed`, then splitmix64's finalizer so near names give far tokens.
uint64_t hash_of(const std::string& text, uint64_t seed) {
  uint64_t h = seed;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

nlohmann::json list3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json list4(const std::array<double, 4>& q) { return {q[0], q[1], q[2], q[3]}; }

std::string six_digits(uint64_t index) {
  char text[32];
  std::snprintf(text, sizeof text, "%06llu", static_cast<unsigned long long>(index));
  return text;
}

}  // namespace

std::string nuscenes_token(const std::string& what) {
  char text[40];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(hash_of(what, 14695981039346656037ULL)),
                static_cast<unsigned long long>(hash_of(what, 0x9e3779b97f4a7c15ULL)));
  return text;
}

V2xSimWriter::V2xSimWriter(std::string root, std::string version, int scene_number, ImageEncoding encoding, std::string location)
    : root_(std::move(root)), version_(std::move(version)), scene_name_("scene_" + std::to_string(scene_number)), encoding_(encoding) {
  log_token_ = nuscenes_token("log/" + scene_name_);
  scene_token_ = nuscenes_token("scene/" + scene_name_);
  logs_.push_back({{"token", log_token_}, {"logfile", scene_name_}, {"vehicle", "actformer-sim"}, {"date_captured", "2026-01-01"}, {"location", location}});
}

std::string V2xSimWriter::channel_token(const std::string& channel) {
  auto it = sensor_of_channel_.find(channel);
  if (it != sensor_of_channel_.end()) return it->second;
  const std::string token = nuscenes_token("sensor/" + channel);
  sensors_.push_back({{"token", token}, {"channel", channel}, {"modality", "camera"}});
  sensor_of_channel_[channel] = token;
  return token;
}

std::string V2xSimWriter::calibrated_token(const std::string& channel, const geometry::PinholeCamera& camera) {
  nlohmann::json translation = list3(camera.vehicle_T_camera.topRightCorner<3, 1>());
  nlohmann::json rotation = list4(wxyz_of_rotation(camera.vehicle_T_camera.topLeftCorner<3, 3>()));
  nlohmann::json intrinsic = {{camera.fx, 0.0, camera.cx}, {0.0, camera.fy, camera.cy}, {0.0, 0.0, 1.0}};
  const std::string key = channel + translation.dump() + rotation.dump() + intrinsic.dump();
  auto it = calibrated_of_key_.find(key);
  if (it != calibrated_of_key_.end()) return it->second;
  const std::string token = nuscenes_token("calibrated_sensor/" + key);
  calibrated_.push_back({{"token", token}, {"sensor_token", channel_token(channel)}, {"translation", translation}, {"rotation", rotation},
                         {"camera_intrinsic", intrinsic}});
  calibrated_of_key_[key] = token;
  return token;
}

Status V2xSimWriter::add_sample(uint64_t index, const std::vector<AgentCapture>& agents, const std::vector<RecordedBox>& boxes) {
  const std::string sample_token = nuscenes_token("sample/" + scene_name_ + "/" + std::to_string(index));
  if (!samples_.empty()) {
    samples_.back()["next"] = sample_token;
  }
  samples_.push_back({{"token", sample_token}, {"timestamp", index}, {"scene_token", scene_token_},
                      {"prev", samples_.empty() ? "" : samples_.back()["token"].get<std::string>()}, {"next", ""}});
  for (const AgentCapture& capture : agents) {
    if (capture.agent == 0 || capture.frame == nullptr) return Status::invalid_argument("V2X-Sim agents are 1..N with a camera frame (0 is the road-side unit)");
    const std::string agent = std::to_string(capture.agent);
    const std::string pose_token = nuscenes_token("ego_pose/" + scene_name_ + "/" + agent + "/" + std::to_string(index));
    ego_poses_.push_back({{"token", pose_token}, {"timestamp", index},
                          {"rotation", list4(wxyz_of_rotation(capture.frame->world_T_vehicle.topLeftCorner<3, 3>()))},
                          {"translation", list3(capture.frame->world_T_vehicle.topRightCorner<3, 1>())}});
    for (const vehicle::CameraImage& image : capture.frame->cameras) {
      const std::string channel = image.name + "_id_" + agent;
      const std::string filename = "sweeps/" + channel + "/" + scene_name_ + "_" + six_digits(index) + "." + extension_of(encoding_);
      const Status written = write_camera_image(root_ + "/" + filename, image.bgr, encoding_);
      if (!written.is_ok()) return written;
      const std::string token = nuscenes_token("sample_data/" + scene_name_ + "/" + channel + "/" + std::to_string(index));
      std::string prev;
      auto last = last_data_of_channel_.find(channel);
      if (last != last_data_of_channel_.end()) {
        prev = sample_data_[last->second]["token"].get<std::string>();
        sample_data_[last->second]["next"] = token;
      }
      last_data_of_channel_[channel] = sample_data_.size();
      sample_data_.push_back({{"token", token}, {"sample_token", sample_token}, {"ego_pose_token", pose_token},
                              {"calibrated_sensor_token", calibrated_token(channel, image.camera)}, {"timestamp", index},
                              {"fileformat", extension_of(encoding_)}, {"is_key_frame", true}, {"height", image.camera.height},
                              {"width", image.camera.width}, {"filename", filename}, {"prev", prev}, {"next", ""}});
    }
  }
  for (const RecordedBox& box : boxes) {
    const std::string instance = nuscenes_token("instance/" + scene_name_ + "/" + box.instance);
    const std::string token = nuscenes_token("sample_annotation/" + scene_name_ + "/" + box.instance + "/" + std::to_string(index));
    std::string prev;
    auto row = instance_row_.find(instance);
    if (row == instance_row_.end()) {
      row = instance_row_.emplace(instance, instances_.size()).first;
      instances_.push_back({{"token", instance}, {"category_token", nuscenes_token(std::string("category/") + nuscenes_category_of(box.object_class))},
                            {"nbr_annotations", 0}, {"first_annotation_token", token}, {"last_annotation_token", token}});
    } else {
      const std::size_t last = last_annotation_of_instance_.at(instance);
      prev = annotations_[last]["token"].get<std::string>();
      annotations_[last]["next"] = token;
    }
    nlohmann::json& inst = instances_[row->second];
    inst["nbr_annotations"] = inst["nbr_annotations"].get<int>() + 1;
    inst["last_annotation_token"] = token;
    last_annotation_of_instance_[instance] = annotations_.size();
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    annotations_.push_back({{"token", token}, {"sample_token", sample_token}, {"instance_token", instance}, {"visibility_token", ""},
                            {"attribute_tokens", nlohmann::json::array()}, {"translation", list3(box.center)},
                            {"size", {box.size.y(), box.size.x(), box.size.z()}}, {"rotation", list4(wxyz_of_rotation(rotation))},
                            {"prev", prev}, {"next", ""}, {"num_lidar_pts", 0}, {"num_radar_pts", 0}});
  }
  return Status::ok();
}

Status V2xSimWriter::finish() {
  nlohmann::json categories = nlohmann::json::array();
  for (BoxClass c : {BoxClass::kCar, BoxClass::kTruck, BoxClass::kPedestrian, BoxClass::kCyclist, BoxClass::kOther}) {
    const std::string name = nuscenes_category_of(c);
    categories.push_back({{"token", nuscenes_token("category/" + name)}, {"name", name}, {"description", ""}});
  }
  nlohmann::json attributes = nlohmann::json::array(), visibility = nlohmann::json::array();
  for (const char* name : {"vehicle.moving", "vehicle.stopped", "vehicle.parked", "pedestrian.moving", "pedestrian.standing", "cycle.with_rider"}) {
    attributes.push_back({{"token", nuscenes_token(std::string("attribute/") + name)}, {"name", name}, {"description", ""}});
  }
  const char* levels[] = {"v0-40", "v40-60", "v60-80", "v80-100"};
  for (int i = 0; i < 4; ++i) visibility.push_back({{"token", std::to_string(i + 1)}, {"level", levels[i]}, {"description", ""}});
  const nlohmann::json maps = nlohmann::json::array({{{"token", nuscenes_token("map/" + scene_name_)}, {"log_tokens", {log_token_}},
                                                      {"category", "semantic_prior"}, {"filename", ""}}});
  const nlohmann::json scenes = nlohmann::json::array(
      {{{"token", scene_token_}, {"log_token", log_token_}, {"nbr_samples", samples_.size()},
        {"first_sample_token", samples_.empty() ? "" : samples_.front()["token"].get<std::string>()},
        {"last_sample_token", samples_.empty() ? "" : samples_.back()["token"].get<std::string>()}, {"name", scene_name_},
        {"description", "exported by actformer_export"}}});
  const std::map<std::string, const nlohmann::json*> tables = {
      {"log", &logs_},           {"map", &maps},          {"category", &categories},   {"attribute", &attributes},
      {"visibility", &visibility}, {"sensor", &sensors_}, {"calibrated_sensor", &calibrated_}, {"ego_pose", &ego_poses_},
      {"instance", &instances_}, {"scene", &scenes},      {"sample", &samples_},       {"sample_data", &sample_data_},
      {"sample_annotation", &annotations_}};
  for (const std::string& name : nuscenes_table_names()) {
    const Status written = write_text_file(root_ + "/" + version_ + "/" + name + ".json", tables.at(name)->dump(1) + "\n");
    if (!written.is_ok()) return written;
  }
  return Status::ok();
}

}  // namespace actformer::datasets

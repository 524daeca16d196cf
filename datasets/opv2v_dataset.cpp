#include "datasets/opv2v_dataset.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "datasets/image_file.h"
#include "datasets/nuscenes_math.h"
#include "datasets/text_file.h"

namespace actformer::datasets {
namespace {

namespace fs = std::filesystem;

// A folder or file stem made only of digits (with a leading '-' when `sign`), as a number.
bool parse_index(const std::string& text, bool sign, int64_t& out) {
  const std::size_t start = sign && !text.empty() && text[0] == '-' ? 1 : 0;
  if (text.size() <= start || text.size() - start > 12) return false;
  for (std::size_t i = start; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
  }
  out = std::stoll(text);
  return true;
}

std::vector<std::string> sorted_entries(const fs::path& folder, bool directories) {
  std::vector<std::string> names;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (directories ? entry.is_directory(error) : entry.is_regular_file(error)) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string image_path(const std::string& cav_folder, uint64_t index, std::size_t camera) {
  return cav_folder + "/" + opv2v_index_name(index) + "_camera" + std::to_string(camera) + ".png";
}

}  // namespace

std::string opv2v_index_name(uint64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(index));
  return name;
}

Result<std::shared_ptr<const Opv2vDataset>> Opv2vDataset::open(const std::string& root, const std::string& split, const std::string& scenario,
                                                               uint64_t frame_period_ns) {
  std::shared_ptr<Opv2vDataset> dataset(new Opv2vDataset());
  dataset->period_ns_ = frame_period_ns;
  const std::string split_folder = root + "/" + split;
  std::error_code error;
  if (!fs::is_directory(split_folder, error)) return Status::not_found(split_folder + ": no split folder '" + split + "' in the OPV2V dataset at " + root);
  for (const std::string& name : sorted_entries(split_folder, true)) {
    if (!scenario.empty() && name != scenario) continue;
    Scene scene{split_folder + "/" + name, {}, {}};
    RecordedScene info{name, 0, {}, {}};
    for (const std::string& cav_name : sorted_entries(scene.folder, true)) {
      int64_t cav = 0;
      if (!parse_index(cav_name, true, cav) || cav < 0 || cav > UINT32_MAX) continue;  // not a cav, or a road-side unit
      const std::string cav_folder = scene.folder + "/" + cav_name;
      std::vector<uint64_t> indices;
      for (const std::string& file : sorted_entries(cav_folder, false)) {
        int64_t index = 0;
        if (file.size() == 11 && file.substr(6) == ".yaml" && parse_index(file.substr(0, 6), false, index)) indices.push_back(static_cast<uint64_t>(index));
      }
      if (info.agents.empty()) {
        info.file_indices = indices;
      } else {
        for (uint64_t index : info.file_indices) {
          if (!std::binary_search(indices.begin(), indices.end(), index)) {
            return Status::not_found(cav_folder + "/" + opv2v_index_name(index) + ".yaml: missing (cav " + std::to_string(info.agents.front()) + " has frame " +
                                     std::to_string(index) + ")");
          }
        }
        if (indices.size() != info.file_indices.size()) {
          return Status::invalid_argument(cav_folder + ": has frames cav " + std::to_string(info.agents.front()) + " has not");
        }
      }
      if (scene.frames.count(static_cast<uint32_t>(cav)) != 0) return Status::invalid_argument(cav_folder + ": a second folder of cav " + std::to_string(cav));
      std::vector<Opv2vCavFrame>& frames = scene.frames[static_cast<uint32_t>(cav)];
      for (uint64_t index : indices) {
        const std::string file = cav_folder + "/" + opv2v_index_name(index) + ".yaml";
        auto text = read_text_file(file);
        if (!text.is_ok()) return text.status();
        auto parsed = parse_opv2v_frame(*text, file);
        if (!parsed.is_ok()) return parsed.status();
        for (std::size_t i = 0; i < parsed->cameras.size(); ++i) {
          if (!fs::is_regular_file(image_path(cav_folder, index, i), error)) {
            return Status::not_found(file + ": field 'camera" + std::to_string(i) + "': no image file " + image_path(cav_folder, index, i));
          }
        }
        frames.push_back(std::move(parsed).value());
      }
      scene.cav_folders[static_cast<uint32_t>(cav)] = cav_folder;
      info.agents.push_back(static_cast<uint32_t>(cav));
    }
    std::sort(info.agents.begin(), info.agents.end());
    if (info.agents.empty()) continue;  // a folder without cavs is not a scenario
    info.frame_count = info.file_indices.size();
    dataset->data_.push_back(std::move(scene));
    dataset->scenes_.push_back(std::move(info));
  }
  if (!scenario.empty() && dataset->scenes_.empty()) return Status::not_found(split_folder + "/" + scenario + ": no scenario with cavs there");
  return std::shared_ptr<const Opv2vDataset>(std::move(dataset));
}

Result<vehicle::CameraFrame> Opv2vDataset::camera_frame_of(const Opv2vCavFrame& parsed, const std::string& cav_folder, uint64_t file_index) {
  vehicle::CameraFrame out;
  const geometry::Mat4 carla_world_T_vehicle = carla_x_to_world(parsed.true_ego_pos);
  out.world_T_vehicle = project_of_carla(carla_world_T_vehicle);
  const geometry::Mat4 carla_vehicle_T_lidar = geometry::inverse_rigid(carla_world_T_vehicle) * carla_x_to_world(parsed.lidar_pose);
  const std::string file = cav_folder + "/" + opv2v_index_name(file_index) + ".yaml";
  for (std::size_t i = 0; i < parsed.cameras.size(); ++i) {
    const Opv2vCamera& c = parsed.cameras[i];
    const std::string field = file + ": field 'camera" + std::to_string(i) + "'";
    auto image = read_camera_image(image_path(cav_folder, file_index, i), 0, 0, field);
    if (!image.is_ok()) return image.status();
    geometry::PinholeCamera camera;
    camera.width = image->cols;
    camera.height = image->rows;
    camera.fx = c.intrinsic(0, 0);
    camera.fy = c.intrinsic(1, 1);
    camera.cx = c.intrinsic(0, 2);
    camera.cy = c.intrinsic(1, 2);
    camera.vehicle_T_camera = project_mount_of_carla(carla_vehicle_T_lidar * geometry::inverse_rigid(c.extrinsic));
    const Status valid = camera.validate();
    if (!valid.is_ok()) return Status::invalid_argument(field + ": " + valid.message());
    out.cameras.push_back({static_cast<uint32_t>(i), "camera" + std::to_string(i), camera, std::move(image).value()});
  }
  return out;
}

std::vector<RecordedBox> Opv2vDataset::boxes_of(const std::vector<const Opv2vCavFrame*>& cavs) {
  std::vector<RecordedBox> boxes;
  std::set<std::string> seen;
  for (const Opv2vCavFrame* cav : cavs) {
    for (const Opv2vVehicle& v : cav->vehicles) {
      if (!seen.insert(v.id).second) continue;
      const Eigen::Vector3d c = v.location + v.center;
      const geometry::Mat4 carla_box = carla_x_to_world({c.x(), c.y(), c.z(), v.angle.x(), v.angle.y(), v.angle.z()});
      const geometry::Mat4 box_pose = project_of_carla(carla_box);
      RecordedBox box;
      box.instance = v.id;
      box.category = "vehicle";
      box.object_class = BoxClass::kCar;
      box.center = box_pose.topRightCorner<3, 1>();
      box.size = 2.0 * v.extent;
      box.yaw = yaw_of(box_pose.topLeftCorner<3, 3>());
      boxes.push_back(std::move(box));
    }
  }
  return boxes;
}

Result<const Opv2vCavFrame*> Opv2vDataset::cav_frame_of(std::size_t scene, std::size_t frame, uint32_t agent) const {
  if (scene >= data_.size()) return Status::not_found("scene " + std::to_string(scene) + " is not in the dataset");
  if (frame >= scenes_[scene].frame_count) return Status::not_found("frame " + std::to_string(frame) + " is not in scenario '" + scenes_[scene].name + "'");
  const auto it = data_[scene].frames.find(agent);
  if (it == data_[scene].frames.end()) return Status::not_found("cav " + std::to_string(agent) + " is not in scenario '" + scenes_[scene].name + "'");
  return &it->second[frame];
}

Result<vehicle::CameraFrame> Opv2vDataset::camera_frame(std::size_t scene, std::size_t frame, uint32_t agent) const {
  auto parsed = cav_frame_of(scene, frame, agent);
  if (!parsed.is_ok()) return parsed.status();
  auto out = camera_frame_of(**parsed, data_[scene].cav_folders.at(agent), scenes_[scene].file_indices[frame]);
  if (!out.is_ok()) return out;
  out->frame_id = frame;
  out->capture_stamp_ns = frame * period_ns_;
  return out;
}

Result<geometry::Mat4> Opv2vDataset::vehicle_pose(std::size_t scene, std::size_t frame, uint32_t agent) const {
  auto parsed = cav_frame_of(scene, frame, agent);
  if (!parsed.is_ok()) return parsed.status();
  return project_of_carla(carla_x_to_world((*parsed)->true_ego_pos));
}

Result<std::vector<RecordedBox>> Opv2vDataset::annotations(std::size_t scene, std::size_t frame) const {
  if (scene >= data_.size() || frame >= scenes_[scene].frame_count) return Status::not_found("frame " + std::to_string(frame) + " of scene " + std::to_string(scene) + " is not in the dataset");
  std::vector<const Opv2vCavFrame*> cavs;
  for (const auto& [cav, frames] : data_[scene].frames) cavs.push_back(&frames[frame]);
  return boxes_of(cavs);
}

}  // namespace actformer::datasets

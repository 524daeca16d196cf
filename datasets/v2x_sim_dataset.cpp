#include "datasets/v2x_sim_dataset.h"

#include <filesystem>

#include "datasets/image_file.h"
#include "datasets/nuscenes_math.h"
#include "datasets/text_file.h"

namespace actformer::datasets {
Result<std::shared_ptr<const V2xSimDataset>> V2xSimDataset::open(const std::string& root, const std::string& version, uint64_t frame_period_ns) {
  std::shared_ptr<V2xSimDataset> dataset(new V2xSimDataset());
  dataset->root_ = root;
  dataset->folder_ = root + "/" + version;
  dataset->period_ns_ = frame_period_ns;
  std::error_code error;
  if (!std::filesystem::is_directory(dataset->folder_, error)) {
    return Status::not_found(dataset->folder_ + ": no table folder (the version '" + version + "' of the V2X-Sim dataset at " + root + ")");
  }
  const std::string folder = dataset->folder_;
  auto tables = NuscenesTables::parse([&](const std::string& table) { return read_text_file(folder + "/" + table + ".json"); }, folder);
  if (!tables.is_ok()) return tables.status();
  dataset->tables_ = std::move(tables).value();
  auto index = index_v2x_sim(dataset->tables_, folder, [&](const std::string& relative) {
    std::error_code e;
    return std::filesystem::is_regular_file(root + "/" + relative, e);
  });
  if (!index.is_ok()) return index.status();
  dataset->index_ = std::move(index).value();
  for (const V2xSimSceneIndex& scene : dataset->index_) dataset->scenes_.push_back(scene.scene);
  return std::shared_ptr<const V2xSimDataset>(std::move(dataset));
}

Result<const V2xSimFrame*> V2xSimDataset::frame_of(std::size_t scene, std::size_t frame) const {
  if (scene >= index_.size()) return Status::not_found("scene " + std::to_string(scene) + " is not in " + folder_);
  if (frame >= index_[scene].frames.size()) {
    return Status::not_found("frame " + std::to_string(frame) + " is not in scene '" + index_[scene].scene.name + "' (" +
                             std::to_string(index_[scene].frames.size()) + " frames)");
  }
  return &index_[scene].frames[frame];
}

Result<const V2xSimAgentFrame*> V2xSimDataset::agent_frame_of(std::size_t scene, std::size_t frame, uint32_t agent) const {
  auto found = frame_of(scene, frame);
  if (!found.is_ok()) return found.status();
  for (const V2xSimAgentFrame& a : (*found)->agents) {
    if (a.agent == agent) return &a;
  }
  return Status::not_found("agent " + std::to_string(agent) + " has no cameras in scene '" + index_[scene].scene.name + "'");
}

Result<geometry::Mat4> V2xSimDataset::vehicle_pose(std::size_t scene, std::size_t frame, uint32_t agent) const {
  auto agent_frame = agent_frame_of(scene, frame, agent);
  if (!agent_frame.is_ok()) return agent_frame.status();
  const std::string& first_pose = tables_.sample_data[(*agent_frame)->cameras.front()].ego_pose_token;
  return tables_.ego_poses[tables_.ego_pose_by_token.at(first_pose)].global_T_ego;
}

Result<vehicle::CameraFrame> V2xSimDataset::camera_frame(std::size_t scene, std::size_t frame, uint32_t agent) const {
  auto found = agent_frame_of(scene, frame, agent);
  if (!found.is_ok()) return found.status();
  const V2xSimAgentFrame* agent_frame = *found;
  vehicle::CameraFrame out;
  out.frame_id = frame;
  out.capture_stamp_ns = frame * period_ns_;
  const std::string& first_pose = tables_.sample_data[agent_frame->cameras.front()].ego_pose_token;
  out.world_T_vehicle = tables_.ego_poses[tables_.ego_pose_by_token.at(first_pose)].global_T_ego;
  const geometry::Mat4 vehicle_T_world = geometry::inverse_rigid(out.world_T_vehicle);
  for (std::size_t sd : agent_frame->cameras) {
    const NuscenesSampleData& data = tables_.sample_data[sd];
    auto camera = camera_of_sample_data(tables_, sd, folder_);
    if (!camera.is_ok()) return camera.status();
    if (data.ego_pose_token != first_pose) {
      camera->vehicle_T_camera = vehicle_T_world * tables_.ego_poses[tables_.ego_pose_by_token.at(data.ego_pose_token)].global_T_ego * camera->vehicle_T_camera;
    }
    const std::size_t sensor = tables_.sensor_by_token.at(tables_.calibrated_sensors[tables_.calibrated_by_token.at(data.calibrated_sensor_token)].sensor_token);
    auto channel = split_agent_channel(tables_.sensors[sensor].channel);
    if (!channel.is_ok()) return channel.status();
    auto image = read_camera_image(root_ + "/" + data.filename, camera->width, camera->height,
                                   folder_ + "/sample_data.json: row " + std::to_string(sd) + ": field 'filename'");
    if (!image.is_ok()) return image.status();
    out.cameras.push_back({static_cast<uint32_t>(out.cameras.size()), channel->name, *camera, std::move(image).value()});
  }
  return out;
}

Result<std::vector<RecordedBox>> V2xSimDataset::annotations(std::size_t scene, std::size_t frame) const {
  auto found = frame_of(scene, frame);
  if (!found.is_ok()) return found.status();
  std::vector<RecordedBox> boxes;
  for (std::size_t row : (*found)->annotations) {
    const NuscenesAnnotation& a = tables_.annotations[row];
    const NuscenesInstance& instance = tables_.instances[tables_.instance_by_token.at(a.instance_token)];
    RecordedBox box;
    box.instance = a.instance_token;
    box.category = tables_.categories[tables_.category_by_token.at(instance.category_token)].name;
    box.object_class = box_class_of_nuscenes_category(box.category);
    box.center = a.translation;
    box.size = {a.size_wlh.y(), a.size_wlh.x(), a.size_wlh.z()};
    box.yaw = yaw_of(a.rotation);
    boxes.push_back(std::move(box));
  }
  return boxes;
}

}  // namespace actformer::datasets

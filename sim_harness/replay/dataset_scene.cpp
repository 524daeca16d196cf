#include "sim_harness/replay/dataset_scene.h"

#include <cmath>
#include <optional>

#include "common/config/scenario_loader.h"
#include "datasets/nuscenes_math.h"
#include "datasets/open_dataset.h"
#include "datasets/recorded_camera_source.h"
#include "sim_harness/sensors/world_feed.h"
#include "sim_harness/world/world.h"

namespace actformer::replay {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kMatchRadiusM = 2.0;
const Eigen::Vector3d kDefaultCarSize(4.5, 1.9, 1.6);

// A camera of the rig as the scenario describes cameras: the optical axis's
// yaw and pitch in the vehicle frame, the horizontal field of view, the mount.
config::CameraSpec camera_spec_of(const vehicle::CameraImage& image) {
  const geometry::Mat4& mount = image.camera.vehicle_T_camera;
  const Eigen::Vector3d axis = mount.block<3, 1>(0, 2);
  config::CameraSpec spec;
  spec.set_name(image.name);
  spec.set_yaw_deg(std::atan2(axis.y(), axis.x()) * kRadToDeg);
  spec.set_pitch_down_deg(std::asin(std::clamp(-axis.z(), -1.0, 1.0)) * kRadToDeg);
  spec.set_fov_deg(2.0 * std::atan(0.5 * image.camera.width / image.camera.fx) * kRadToDeg);
  spec.set_x_m(mount(0, 3));
  spec.set_y_m(mount(1, 3));
  spec.set_z_m(mount(2, 3));
  return spec;
}

Result<config::Scenario> scenario_of(datasets::DatasetFormat format, const datasets::RecordedDataset& dataset, std::size_t scene) {
  const datasets::RecordedScene& s = dataset.scenes()[scene];
  config::Scenario scenario;
  scenario.set_name(std::string("dataset:") + datasets::name_of(format) + ":" + s.name);
  scenario.set_frames(static_cast<int>(s.frame_count));
  scenario.set_rate_hz(1e9 / static_cast<double>(dataset.frame_period_ns()));
  scenario.mutable_town()->set_building_fill(0);
  scenario.mutable_connected()->set_count(static_cast<int>(s.agents.size()));
  scenario.mutable_traffic()->set_count(0);
  scenario.mutable_pedestrians()->set_count(0);
  auto first = dataset.camera_frame(scene, 0, s.agents.front());
  if (!first.is_ok()) return first.status();
  if (first->cameras.empty()) return Status::invalid_argument("agent " + std::to_string(s.agents.front()) + " of scene '" + s.name + "' has no cameras");
  config::CameraRig* rig = scenario.mutable_rig();
  rig->set_image_width(first->cameras.front().camera.width);
  rig->set_image_height(first->cameras.front().camera.height);
  for (const vehicle::CameraImage& image : first->cameras) *rig->add_camera() = camera_spec_of(image);
  return scenario;
}

bool finite_positive(const datasets::RecordedBox& b) {
  return b.center.allFinite() && b.size.allFinite() && std::isfinite(b.yaw) && (b.size.array() > 0).all();
}

// The finite, positive box nearest `at` within kMatchRadiusM (in x, y) not used yet.
std::optional<std::size_t> nearest_unused(const std::vector<datasets::RecordedBox>& boxes, const std::vector<bool>& used, const Eigen::Vector3d& at) {
  std::optional<std::size_t> best;
  double nearest = kMatchRadiusM;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double d = (boxes[i].center - at).head<2>().norm();
    if (!used[i] && d < nearest && finite_positive(boxes[i])) nearest = d, best = i;
  }
  return best;
}

}  // namespace

Result<std::shared_ptr<const DatasetScene>> DatasetScene::open(const DatasetFlags& flags) {
  auto format = datasets::parse_dataset_format(flags.format);
  if (!format.is_ok()) return Status::invalid_argument("--format: " + format.status().message());
  const std::string collection = flags.collection.empty() ? datasets::default_collection(*format) : flags.collection;
  const std::string restrict_to = *format == datasets::DatasetFormat::kOpv2v ? flags.scene : "";
  auto dataset = datasets::open_recorded_dataset(*format, flags.dir, collection, restrict_to);
  if (!dataset.is_ok()) return dataset.status();
  std::shared_ptr<DatasetScene> scene(new DatasetScene());
  scene->format_ = *format;
  scene->dataset_ = std::move(dataset).value();
  if (scene->dataset_->scenes().empty()) return Status::not_found(flags.dir + ": the dataset has no scenes");
  if (!flags.scene.empty()) {
    auto found = scene->dataset_->find_scene(flags.scene);
    if (!found.is_ok()) return Status::not_found("--scene: " + found.status().message());
    scene->scene_ = *found;
  }
  const datasets::RecordedScene& s = scene->scene();
  if (s.agents.empty() || s.frame_count == 0) return Status::invalid_argument("scene '" + s.name + "' has no agents with cameras or no frames");
  auto scenario = scenario_of(*format, *scene->dataset_, scene->scene_);
  if (!scenario.is_ok()) return scenario.status();
  scene->scenario_ = std::move(scenario).value();
  scene->digest_ = config::scenario_digest(scene->scenario_);
  return std::shared_ptr<const DatasetScene>(std::move(scene));
}

std::string DatasetScene::describe() const {
  std::string agents;
  for (uint32_t a : scene().agents) agents += (agents.empty() ? "" : ",") + std::to_string(a);
  return std::string(datasets::name_of(format_)) + " scene '" + scene().name + "': " + std::to_string(vehicles()) + " vehicles (" +
         (format_ == datasets::DatasetFormat::kOpv2v ? "cavs " : "agents ") + agents + "), " + std::to_string(scene().frame_count) +
         " frames at " + std::to_string(scenario_.rate_hz()) + " Hz";
}

Result<msg::WorldState> DatasetScene::world_state(uint64_t frame) const {
  auto boxes = dataset_->annotations(scene_, frame);
  if (!boxes.is_ok()) return boxes.status();
  std::vector<bool> used(boxes->size(), false);
  std::vector<sim::ActorBox> actors;
  for (uint32_t k = 0; k < vehicles(); ++k) {
    auto pose = dataset_->vehicle_pose(scene_, frame, agent_of(k));
    if (!pose.is_ok()) return pose.status();
    const Eigen::Vector3d at = pose->topRightCorner<3, 1>();
    sim::ActorBox box;
    box.id = k;
    box.connected = true;
    box.size = kDefaultCarSize;
    if (const std::optional<std::size_t> own = nearest_unused(*boxes, used, at)) {
      used[*own] = true;
      box.size = (*boxes)[*own].size;
    }
    box.center = at + Eigen::Vector3d(0, 0, 0.5 * box.size.z());
    box.yaw = datasets::yaw_of(pose->topLeftCorner<3, 3>());
    actors.push_back(box);
  }
  uint64_t skipped = 0;
  for (std::size_t i = 0; i < boxes->size(); ++i) {
    const datasets::RecordedBox& b = (*boxes)[i];
    if (used[i]) continue;
    if (b.object_class == datasets::BoxClass::kOther || !finite_positive(b) || actors.size() >= sim::kMaxWorldActors) {
      ++skipped;
      continue;
    }
    sim::ActorBox box;
    box.id = static_cast<uint32_t>(actors.size());
    box.actor_class = static_cast<sim::ActorClass>(b.object_class);
    box.center = b.center;
    box.size = b.size;
    box.yaw = b.yaw;
    box.velocity = b.speed_mps * Eigen::Vector2d(std::cos(b.yaw), std::sin(b.yaw));
    actors.push_back(box);
  }
  skipped_boxes_ += skipped;
  msg::WorldState state;
  state.frame_id(frame);
  state.sim_time_ns(frame * dataset_->frame_period_ns());
  state.scenario_digest(digest_);
  std::vector<msg::Actor> messages;
  for (const sim::ActorBox& a : actors) messages.push_back(sim::to_message(a));
  state.actors(std::move(messages));
  return state;
}

Result<std::unique_ptr<vehicle::CameraSource>> DatasetScene::cameras(uint32_t vehicle) const {
  if (vehicle >= vehicles()) {
    return Status::invalid_argument("--id " + std::to_string(vehicle) + ": scene '" + scene().name + "' has vehicles 0.." + std::to_string(vehicles() - 1));
  }
  auto source = datasets::RecordedCameraSource::create(dataset_, scene_, agent_of(vehicle));
  if (!source.is_ok()) return source.status();
  return std::unique_ptr<vehicle::CameraSource>(std::move(source).value());
}

}  // namespace actformer::replay

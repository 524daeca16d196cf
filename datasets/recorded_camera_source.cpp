#include "datasets/recorded_camera_source.h"

#include <algorithm>

#include "datasets/opv2v_dataset.h"
#include "datasets/v2x_sim_dataset.h"

namespace actformer::datasets {
namespace {

Status check_agent(const RecordedDataset& dataset, std::size_t scene, uint32_t agent) {
  if (scene >= dataset.scenes().size()) return Status::not_found("scene " + std::to_string(scene) + " is not in the dataset");
  const RecordedScene& s = dataset.scenes()[scene];
  if (std::find(s.agents.begin(), s.agents.end(), agent) != s.agents.end()) return Status::ok();
  std::string known;
  for (uint32_t a : s.agents) known += (known.empty() ? "" : ", ") + std::to_string(a);
  return Status::not_found("scene '" + s.name + "' has no agent " + std::to_string(agent) + " with cameras (agents: " + (known.empty() ? "none" : known) + ")");
}

}  // namespace

Result<std::unique_ptr<RecordedCameraSource>> RecordedCameraSource::create(std::shared_ptr<const RecordedDataset> dataset, std::size_t scene,
                                                                         uint32_t agent) {
  const Status valid = check_agent(*dataset, scene, agent);
  if (!valid.is_ok()) return valid;
  return std::unique_ptr<RecordedCameraSource>(new RecordedCameraSource(std::move(dataset), scene, agent));
}

Result<vehicle::CameraFrame> RecordedCameraSource::grab(const vehicle::FrameTick& tick) {
  return dataset_->camera_frame(scene_, static_cast<std::size_t>(tick.frame_id), agent_);
}

Result<std::vector<RecordedBox>> RecordedCameraSource::annotations(uint64_t frame_id) const {
  return dataset_->annotations(scene_, static_cast<std::size_t>(frame_id));
}

Result<std::unique_ptr<V2xSimSource>> V2xSimSource::open(const std::string& root, const std::string& version, const std::string& scene, uint32_t agent) {
  auto dataset = V2xSimDataset::open(root, version);
  if (!dataset.is_ok()) return dataset.status();
  auto index = (*dataset)->find_scene(scene);
  if (!index.is_ok()) return index.status();
  const Status valid = check_agent(**dataset, *index, agent);
  if (!valid.is_ok()) return valid;
  return std::unique_ptr<V2xSimSource>(new V2xSimSource(*dataset, *index, agent));
}

Result<std::unique_ptr<Opv2vSource>> Opv2vSource::open(const std::string& root, const std::string& split, const std::string& scenario, uint32_t cav) {
  auto dataset = Opv2vDataset::open(root, split, scenario);
  if (!dataset.is_ok()) return dataset.status();
  auto index = (*dataset)->find_scene(scenario);
  if (!index.is_ok()) return index.status();
  const Status valid = check_agent(**dataset, *index, cav);
  if (!valid.is_ok()) return valid;
  return std::unique_ptr<Opv2vSource>(new Opv2vSource(*dataset, *index, cav));
}

}  // namespace actformer::datasets

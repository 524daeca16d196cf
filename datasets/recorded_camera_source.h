#pragma once
// One agent of one scene of a recorded dataset as a vehicle::CameraSource:
// grab(tick) gives the agent's camera frame number tick.frame_id of the
// scene (frames are numbered 0.. in scene order), its stamp frame * the
// dataset's frame period. annotations(frame) gives that frame's boxes, for
// grading. V2xSimSource and Opv2vSource open their format and pick the
// scene by name; the agent must be one of the scene's agents.

#include <memory>
#include <string>

#include "common/vehicle/camera_source.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

class RecordedCameraSource : public vehicle::CameraSource {
 public:
  // Fails when the scene has no such agent.
  static Result<std::unique_ptr<RecordedCameraSource>> create(std::shared_ptr<const RecordedDataset> dataset, std::size_t scene, uint32_t agent);

  Result<vehicle::CameraFrame> grab(const vehicle::FrameTick& tick) override;
  Result<std::vector<RecordedBox>> annotations(uint64_t frame_id) const;
  const RecordedScene& scene() const { return dataset_->scenes()[scene_]; }
  uint32_t agent() const { return agent_; }
  const RecordedDataset& dataset() const { return *dataset_; }

 protected:
  RecordedCameraSource(std::shared_ptr<const RecordedDataset> dataset, std::size_t scene, uint32_t agent)
      : dataset_(std::move(dataset)), scene_(scene), agent_(agent) {}

 private:
  std::shared_ptr<const RecordedDataset> dataset_;
  std::size_t scene_;
  uint32_t agent_;
};

// V2X-Sim 2.0: the tables of <root>/<version>, scene `scene` ("scene_5"), agent 1..N.
class V2xSimSource final : public RecordedCameraSource {
 public:
  static Result<std::unique_ptr<V2xSimSource>> open(const std::string& root, const std::string& version, const std::string& scene, uint32_t agent);

 private:
  using RecordedCameraSource::RecordedCameraSource;
};

// OPV2V: <root>/<split>/<scenario>, cav `cav`.
class Opv2vSource final : public RecordedCameraSource {
 public:
  static Result<std::unique_ptr<Opv2vSource>> open(const std::string& root, const std::string& split, const std::string& scenario, uint32_t cav);

 private:
  using RecordedCameraSource::RecordedCameraSource;
};

}  // namespace actformer::datasets

#pragma once
// A V2X-Sim 2.0 download (or an export of ours) as a RecordedDataset:
// <root>/<version>/*.json (the nuScenes tables, nuscenes_tables.h) and the
// images they name, relative to <root> (sweeps/<CHANNEL>/scene_<n>_<6 digits>.jpg).
// Opening reads and checks every table and that every camera image exists;
// camera_frame() reads and decodes the agent's images.
//
// Conversions (docs/DATASETS.md): calibrated_sensor (sensor -> ego) is the
// camera mount, ego_pose (ego -> global) the vehicle pose, both already in
// the project's axes; when an agent's cameras of one sample carry different
// ego poses, the frame takes the first camera's and folds the difference
// into the others' mounts. Annotation sizes (w, l, h) become (l, w, h), the
// rotation its yaw. The camera name is the channel without `_id_<a>`.

#include <memory>
#include <string>

#include "datasets/nuscenes_tables.h"
#include "datasets/recorded_dataset.h"
#include "datasets/v2x_sim_index.h"

namespace actformer::datasets {

// V2X-Sim records at 5 Hz (third-party code; the timestamps are file indices, not times).
inline constexpr uint64_t kV2xSimFramePeriodNs = 200'000'000;

class V2xSimDataset final : public RecordedDataset {
 public:
  // `version`: the folder of the tables ("v2.0-mini", "v1.0-mini", "v2.0").
  static Result<std::shared_ptr<const V2xSimDataset>> open(const std::string& root, const std::string& version,
                                                           uint64_t frame_period_ns = kV2xSimFramePeriodNs);

  const std::vector<RecordedScene>& scenes() const override { return scenes_; }
  Result<vehicle::CameraFrame> camera_frame(std::size_t scene, std::size_t frame, uint32_t agent) const override;
  Result<geometry::Mat4> vehicle_pose(std::size_t scene, std::size_t frame, uint32_t agent) const override;
  Result<std::vector<RecordedBox>> annotations(std::size_t scene, std::size_t frame) const override;
  uint64_t frame_period_ns() const override { return period_ns_; }

 private:
  V2xSimDataset() = default;
  Result<const V2xSimFrame*> frame_of(std::size_t scene, std::size_t frame) const;
  Result<const V2xSimAgentFrame*> agent_frame_of(std::size_t scene, std::size_t frame, uint32_t agent) const;

  std::string root_, folder_;
  uint64_t period_ns_ = kV2xSimFramePeriodNs;
  NuscenesTables tables_;
  std::vector<V2xSimSceneIndex> index_;
  std::vector<RecordedScene> scenes_;
};

}  // namespace actformer::datasets

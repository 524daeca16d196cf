#pragma once
// One scene of a recorded dataset, as every process of a replayed run sees
// it: the world server publishes its frames, each vehicle process grabs its
// cameras, the launcher counts its vehicles. All of them open it from the
// same DatasetFlags and so derive the same scenario (and digest).
//
// Vehicles: vehicle k is the scene's k-th agent in ascending order (V2X-Sim
// agent k + 1, the road-side unit 0 having no cameras; OPV2V the k-th cav id).
//
// The derived scenario (scenario()) names the format and the scene, holds
// the scene's frame count and rate, one connected vehicle per agent, no
// traffic or pedestrians of its own, a town without buildings, vehicle 0's
// camera rig at frame 0 (width, height, mounts, field of view: what the
// grader's visibility check renders with) and the default BEV grid.
//
// Frames (world_state()): the connected actors 0..N-1 are the agents, at
// their recorded pose (centre = pose + half the height, yaw = the pose's;
// size from the annotation whose centre lies within 2 m of it, else a
// 4.5 x 1.9 x 1.6 m car); the other actors are the frame's annotations of a
// class the project detects. Boxes that are not finite and positive, or of
// another class, are skipped and counted; at most kMaxWorldActors actors.

#include <atomic>
#include <memory>
#include <string>

#include "actformer/config/scenario.pb.h"
#include "common/pubsub/messages.h"
#include "common/vehicle/camera_source.h"
#include "datasets/dataset_format.h"
#include "datasets/recorded_dataset.h"
#include "sim_harness/replay/dataset_flags.h"

namespace actformer::replay {

class DatasetScene {
 public:
  // Opens the dataset and picks the scene (errors name the flag, the file, the field).
  static Result<std::shared_ptr<const DatasetScene>> open(const DatasetFlags& flags);

  const config::Scenario& scenario() const { return scenario_; }
  const datasets::RecordedScene& scene() const { return dataset_->scenes()[scene_]; }
  uint32_t vehicles() const { return static_cast<uint32_t>(scene().agents.size()); }
  // The dataset's agent id (V2X-Sim agent, OPV2V cav) of vehicle `vehicle`.
  uint32_t agent_of(uint32_t vehicle) const { return scene().agents.at(vehicle); }
  // "v2x-sim scene 'scene_0': 5 vehicles (agents 1,2,3,4,5), 20 frames at 5 Hz".
  std::string describe() const;

  // Frame `frame` of the scene, run id and last_frame unset.
  Result<msg::WorldState> world_state(uint64_t frame) const;
  // The cameras of vehicle `vehicle`: a datasets::RecordedCameraSource.
  Result<std::unique_ptr<vehicle::CameraSource>> cameras(uint32_t vehicle) const;
  // Annotations left out of world_state() so far (not finite, not positive, another class, over the actor limit).
  uint64_t skipped_boxes() const { return skipped_boxes_; }

 private:
  DatasetScene() = default;

  datasets::DatasetFormat format_ = datasets::DatasetFormat::kV2xSim;
  std::shared_ptr<const datasets::RecordedDataset> dataset_;
  std::size_t scene_ = 0;
  config::Scenario scenario_;
  uint64_t digest_ = 0;
  mutable std::atomic<uint64_t> skipped_boxes_{0};
};

}  // namespace actformer::replay

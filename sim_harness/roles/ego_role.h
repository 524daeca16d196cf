#pragma once
// The ego role of a vehicle process, wired to the simulator: an EgoNode on
// a DDS node over the vehicle's sensors, ticked by a world feed of its own,
// observed by the Grader (ground truth, AP), the FrameRecorder (records,
// pictures) and, with --mcap or --foxglove-ws, a RunRecorder, each seeing
// a frame id once (ego::FirstResultPerFrame). actformer_ego runs one alone; actformer_vehicle runs one beside an AgentRole over the
// same (shared) sensors.
//
// Lifetime: create(), run() until the world's last frame is done, then
// finish() for the stats (written whole to --stats: a conductor on another
// host takes the file's existence as "the ego is done").

#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/core/worker.h"
#include "common/pubsub/dds/dds_node.h"
#include "ego/ego_flags.h"
#include "ego/first_result_per_frame.h"
#include "ego/frame_recorder.h"
#include "recording/run/recording_flags.h"
#include "sim_harness/grading/grader.h"
#include "sim_harness/sensors/simulated_vehicle.h"

namespace actformer::roles {

struct EgoRoleFlags {
  ego::EgoFlags ego;  // --id among them
  ego::RecorderOptions recorder;
  std::string stats_path;
  double idle_exit_s = 0;  // 0: wait for frames forever
  recording::RecordingFlags recording;
};

// The ego's flags, --records, --pictures, --picture-every, --stats,
// --idle-exit and the recording flags.
void add_ego_role_flags(CLI::App& app, EgoRoleFlags& flags);

class EgoRole {
 public:
  // `options` from ego::resolve_ego_options; `vehicle` made with its model.
  // `sensors`: the vehicle's (or a SharedCapture over them).
  static Result<std::unique_ptr<EgoRole>> create(const EgoRoleFlags& flags, ego::EgoOptions options, pubsub::DdsNode& dds,
                                                 const sim::SimulatedVehicle& vehicle, std::shared_ptr<vehicle::SensorSource> sensors);
  ~EgoRole();

  // Ticks the node until the run ends (ego::run_until_done).
  void run();
  // The stats (node, grader, recording, samples, and `extra`), logged and written to --stats.
  nlohmann::json finish(const nlohmann::json& extra = nlohmann::json::object());

 private:
  EgoRole(const EgoRoleFlags& flags, pubsub::DdsNode& dds) : flags_(flags), dds_(dds) {}

  EgoRoleFlags flags_;
  pubsub::DdsNode& dds_;
  uint32_t ego_id_ = 0;
  std::shared_ptr<grading::Grader> grader_;
  std::shared_ptr<ego::FirstResultPerFrame> once_;  // in front of the grader, the recorder and the recording
  std::unique_ptr<recording::RunRecording> recording_;
  std::shared_ptr<Worker> worker_;  // every event and tick: the node is single-threaded
  std::unique_ptr<ego::EgoNode> node_;
  sim::FeedWiring wiring_;  // last: its callbacks stop first
};

}  // namespace actformer::roles

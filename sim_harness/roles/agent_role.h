#pragma once
// The agent role of a vehicle process, wired to the simulator: an AgentNode
// on a DDS node over the vehicle's sensors (with the application faults
// its flags ask for), ticked by a world feed of its own; with --agent-mcap,
// an AgentRecording of the partner's own cameras and poses (its sensors
// then keep their images), told of every ego's Detections so that it
// writes between frames. actformer_agent runs one alone; actformer_vehicle
// runs one beside an EgoRole over the same (shared) sensors.

#include <memory>
#include <string>

#include "agent/agent_flags.h"
#include "agent/agent_node.h"
#include "common/pubsub/dds/dds_node.h"
#include "recording/run/agent_recording.h"
#include "sim_harness/sensors/simulated_vehicle.h"

namespace actformer::roles {

class AgentRole {
 public:
  // `sensors`: the vehicle's (or a SharedCapture over them).
  static Result<std::unique_ptr<AgentRole>> create(const agent::AgentFlags& flags, const recording::AgentRecordingFlags& recording,
                                                   pubsub::DdsNode& dds, const sim::SimulatedVehicle& vehicle,
                                                   std::shared_ptr<vehicle::SensorSource> sensors);
  ~AgentRole();

  // Serves until the last frame plus the linger time (agent::serve_until_done); the exit status.
  int serve();
  // Closes the recording, if any; writes the counters (and the
  // recording's) as JSON to --agent-stats, if given; them as one line.
  std::string finish();

 private:
  AgentRole(const agent::AgentFlags& flags, pubsub::DdsNode& dds) : flags_(flags), dds_(dds) {}

  agent::AgentFlags flags_;
  pubsub::DdsNode& dds_;
  std::unique_ptr<recording::AgentRecording> recording_;  // before the node: it outlives the node's calls
  std::unique_ptr<pubsub::Subscription> detections_;      // the egos' Detections, for the recording
  std::unique_ptr<agent::AgentNode> node_;
  sim::FeedWiring wiring_;  // last: its callbacks stop first
};

}  // namespace actformer::roles

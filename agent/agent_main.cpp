// actformer_agent: one partner vehicle. The wiring: the simulator (a
// WorldFeed and simulated sensors, or simulated cameras and an ONNX
// backbone) feeds an AgentNode, which publishes AgentPose and answers
// QueryRequests. The role is sim_harness/roles/agent_role.h; the flags,
// agent_flags.h and (--agent-mcap) recording/run/agent_recording.h.
//
//   actformer_agent --id 1 --scenario intersection

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/core/frame_allocator.h"
#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "sim_harness/roles/agent_role.h"
#include "sim_harness/replay/replay_vehicle.h"

namespace {

// Errors at startup: logged, exit status 2.
int refuse(const actformer::Status& status) {
  spdlog::error("{}", status.message());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  keep_frame_buffers_in_heap();
  CLI::App app{"ActFormer-DDS partner agent"};
  agent::AgentFlags flags;
  sim::VehicleFlags vehicle_flags;
  replay::DatasetFlags dataset;
  pubsub::TransportOptions transport;
  recording::AgentRecordingFlags recording;
  replay::add_vehicle_source_flags(app, vehicle_flags, dataset);
  agent::add_agent_flags(app, flags);
  recording::add_agent_recording_flags(app, recording, /*with_format=*/true);
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto vehicle = replay::vehicle_for(vehicle_flags, dataset, flags.options.agent_id);
  if (!vehicle.is_ok()) return refuse(vehicle.status());
  auto dds = pubsub::open_dds_node(pubsub::agent_node_name(flags.options.agent_id), transport);
  if (!dds.is_ok()) return refuse(dds.status());
  auto role = roles::AgentRole::create(flags, recording, *dds, *vehicle, vehicle->sensors);
  if (!role.is_ok()) return refuse(role.status());
  pubsub::install_stop_handlers();
  spdlog::info("{} up: scenario '{}', {} cameras", dds->name, vehicle->scenario.name(), vehicle->scenario.rig().camera_size());
  const int exit_code = (*role)->serve();
  spdlog::info("{} done: {}", dds->name, (*role)->finish());
  dds->write_traffic();
  return exit_code;
}

// actformer_vehicle: one vehicle that is both an agent and an ego. It
// serves its partners' requests and asks them its own, from one sensor
// source: each frame is rendered and run through the backbone once
// (vehicle::SharedCapture), and the agent serves from the same frames its
// ego reads. On the wire it is two participants, agent_K and ego_K, exactly
// as the separate processes are, so peers, identities and the world's
// start gate see no difference. --traffic-json DIR/x.traffic.json writes
// DIR/agent_K.traffic.json and DIR/ego_K.traffic.json. --mcap records the
// ego's channels, --agent-mcap the agent's own cameras and poses, with
// the same --record-image-width and --record-jpeg-quality.
//
//   actformer_vehicle --id 2 --mode active --egos 0,1,3,4 --stats run/ego_2/ego_stats.json

#include <filesystem>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/core/frame_allocator.h"
#include "common/config/vocabulary.h"
#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "common/vehicle/shared_capture.h"
#include "sim_harness/roles/agent_role.h"
#include "sim_harness/roles/ego_role.h"
#include "sim_harness/replay/replay_vehicle.h"

namespace {

// Errors at startup: logged, exit status 2.
int refuse(const actformer::Status& status) {
  spdlog::error("{}", status.message());
  return 2;
}

// The traffic file of `node` beside the one the flags name.
void put_traffic_beside(actformer::pubsub::DdsNode& node, const std::string& given) {
  if (!given.empty()) node.traffic_json = (std::filesystem::path(given).parent_path() / (node.name + ".traffic.json")).string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  keep_frame_buffers_in_heap();
  CLI::App app{"ActFormer-DDS vehicle: an agent and an ego over one sensor source"};
  roles::EgoRoleFlags ego_flags;
  agent::AgentFlags agent_flags;
  sim::VehicleFlags vehicle_flags;
  replay::DatasetFlags dataset;
  recording::AgentRecordingFlags agent_recording;
  pubsub::TransportOptions transport;
  replay::add_vehicle_source_flags(app, vehicle_flags, dataset, /*with_model=*/false);
  roles::add_ego_role_flags(app, ego_flags);
  agent::add_agent_flags(app, agent_flags, /*with_id=*/false);
  recording::add_agent_recording_flags(app, agent_recording, /*with_format=*/false);  // the format flags are the ego's
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);
  agent_recording.sinks.chunk_kb = ego_flags.recording.sinks.chunk_kb;
  agent_recording.images = ego_flags.recording.images;

  auto backbone = config::parse_backbone_kind(vehicle_flags.backbone);
  if (!backbone.is_ok()) return refuse(backbone.status());
  auto options = ego::resolve_ego_options(ego_flags.ego, *backbone);
  if (!options.is_ok()) return refuse(options.status());
  const uint32_t id = options->ego_id;
  agent_flags.options.agent_id = id;
  auto vehicle = replay::vehicle_for(vehicle_flags, dataset, id, &options->model);
  if (!vehicle.is_ok()) return refuse(vehicle.status());
  auto shared = std::make_shared<vehicle::SharedCapture>(vehicle->sensors, agent_flags.options.ring_frames + 2);
  auto agent_dds = pubsub::open_dds_node(pubsub::agent_node_name(id), transport);
  if (!agent_dds.is_ok()) return refuse(agent_dds.status());
  auto ego_dds = pubsub::open_dds_node(pubsub::ego_node_name(id), transport);
  if (!ego_dds.is_ok()) return refuse(ego_dds.status());
  const std::string traffic_json = agent_dds->traffic_json;
  for (pubsub::DdsNode* node : {&*agent_dds, &*ego_dds}) put_traffic_beside(*node, traffic_json);
  auto agent = roles::AgentRole::create(agent_flags, agent_recording, *agent_dds, *vehicle, shared);
  if (!agent.is_ok()) return refuse(agent.status());
  auto ego = roles::EgoRole::create(ego_flags, *options, *ego_dds, *vehicle, shared);
  if (!ego.is_ok()) return refuse(ego.status());
  pubsub::install_stop_handlers();
  spdlog::info("vehicle_{} up: mode {}, scenario '{}'", id, ego_flags.ego.mode, vehicle->scenario.name());
  int agent_exit = 0;
  std::thread serving([&] { agent_exit = (*agent)->serve(); });
  (*ego)->run();
  (*ego)->finish({{"capture", {{"captures", shared->captures()}, {"shared", shared->shared()}, {"recaptured", shared->recaptured()}}}});
  serving.join();
  spdlog::info("{} done: {}", agent_dds->name, (*agent)->finish());
  agent_dds->write_traffic();
  ego_dds->write_traffic();
  return agent_exit;
}

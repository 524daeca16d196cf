// actformer_agent: one partner vehicle. The wiring: the simulator (a
// WorldFeed and simulated sensors, or simulated cameras and an ONNX
// backbone) feeds an AgentNode, which publishes AgentPose and answers
// QueryRequests. The flags are agent_flags.h; serving to the end, agent_run.h.
//
//   actformer_agent --id 1 --scenario intersection

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "agent/agent_flags.h"
#include "agent/agent_run.h"
#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "sim_harness/sensors/simulated_vehicle.h"

namespace {

// Errors at startup: logged, exit status 2.
int refuse(const actformer::Status& status) {
  spdlog::error("{}", status.message());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"ActFormer-DDS partner agent"};
  agent::AgentFlags flags;
  sim::VehicleFlags vehicle_flags;
  pubsub::TransportOptions transport;
  sim::add_vehicle_flags(app, vehicle_flags);
  agent::add_agent_flags(app, flags);
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  agent::AgentOptions options = flags.options;
  auto faults = agent::application_faults(flags);
  if (!faults.is_ok()) return refuse(faults.status());
  auto vehicle = sim::simulated_vehicle(vehicle_flags, options.agent_id);
  if (!vehicle.is_ok()) return refuse(vehicle.status());
  options.threaded = true;
  options.feature_model = vehicle->model.name();
  options.feature_model_digest = vehicle->model.digest;
  const std::string name = pubsub::agent_node_name(options.agent_id);
  auto dds = pubsub::open_dds_node(name, transport);
  if (!dds.is_ok()) return refuse(dds.status());
  auto node = agent::AgentNode::create(*dds->bus, options, agent::with_faults(vehicle->sensors, *faults, options.agent_id));
  if (!node.is_ok()) return refuse(node.status());
  agent::AgentNode* agent_node = node->get();
  auto wiring = sim::wire_world_feed(
      *dds->bus, *vehicle, options.agent_id, [agent_node](const vehicle::FrameTick& tick) { agent_node->on_frame(tick); },
      [agent_node](pubsub::FramePathReport& report) { agent_node->declare_paths(report); });
  if (!wiring.is_ok()) return refuse(wiring.status());
  pubsub::install_stop_handlers();
  spdlog::info("{} up: scenario '{}', {} cameras", name, vehicle->scenario.name(), vehicle->scenario.rig().camera_size());
  const sim::WorldFeed* feed = wiring->feed.get();
  const int exit_code = agent::serve_until_done(
      *agent_node, name, {flags.linger_s, flags.no_world_exit_s, [feed] { return feed->accepted(); }, pubsub::stop_requested});
  spdlog::info("{} done: {}", name, agent::agent_summary(*agent_node, feed->rejected(), dds->bus->callback_exceptions()));
  dds->write_traffic();
  return exit_code;
}

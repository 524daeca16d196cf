// actformer_agent: one partner vehicle. Renders its cameras from WorldState,
// runs its backbone, publishes AgentPose and answers QueryRequests.
//
//   actformer_agent --id 1 --scenario intersection

#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "agent/agent_node.h"
#include "agent/onnx_backbone.h"
#include "agent/simulated_backbone.h"
#include "common/accounting/traffic_report.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/dds/transport_cli.h"
#include "common/pubsub/link_stats_publisher.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"ActFormer-DDS partner agent"};
  agent::AgentOptions options;
  std::string scenario_name = sim::kDefaultScenario, model_path, backbone_kind = "sim", onnx_path;
  double linger_s = 3.0;
  app.add_option("--id", options.agent_id, "connected vehicle index of this agent (1..N-1; 0 is the ego)")->required();
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--model", model_path, "feature model file (default: built-in model)");
  app.add_option("--backbone", backbone_kind, "sim or onnx")->check(CLI::IsMember({"sim", "onnx"}));
  app.add_option("--onnx", onnx_path, "ONNX network for --backbone onnx");
  app.add_option("--ring", options.ring_frames, "frames of features to keep")->check(CLI::Range(1, 64));
  app.add_option("--egos", options.egos, "ego ids to open response topics for up front");
  app.add_option("--linger", linger_s, "seconds to keep serving after the last frame");
  pubsub::TransportOptions transport;
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  options.scenario = *scenario;
  options.threaded = true;
  auto model = features::load_feature_model(model_path);
  if (!model.is_ok()) {
    spdlog::error("{}", model.status().message());
    return 2;
  }
  std::unique_ptr<agent::Backbone> backbone;
  if (backbone_kind == "onnx") {
    auto onnx = agent::OnnxBackbone::load(onnx_path, model->stride());
    if (!onnx.is_ok()) {
      spdlog::error("{}", onnx.status().message());
      return 2;
    }
    backbone = std::move(onnx).value();
  } else {
    backbone = std::make_unique<agent::SimulatedBackbone>(*model);
  }
  auto transport_config = transport.resolve();
  if (!transport_config.is_ok()) {
    spdlog::error("{}", transport_config.status().message());
    return 2;
  }
  const std::string name = "agent_" + std::to_string(options.agent_id);
  auto bus = pubsub::DdsBus::create(name, *transport_config);
  if (!bus.is_ok()) {
    spdlog::error("{}", bus.status().to_string());
    return 2;
  }
  auto link_stats = pubsub::LinkStatsPublisher::create(**bus);
  if (link_stats.is_ok()) (*link_stats)->start();
  auto node = agent::AgentNode::create(**bus, options, std::move(backbone));
  if (!node.is_ok()) {
    spdlog::error("{}", node.status().message());
    return 2;
  }
  pubsub::install_stop_handlers();
  spdlog::info("{} up: scenario '{}', {} cameras", name, scenario->name(), scenario->rig().camera_size());
  auto last_frame_at = std::chrono::steady_clock::time_point::max();
  while (!pubsub::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if ((*node)->saw_last_frame() && last_frame_at == std::chrono::steady_clock::time_point::max()) {
      last_frame_at = std::chrono::steady_clock::now();
    }
    if (std::chrono::steady_clock::now() - last_frame_at > std::chrono::duration<double>(linger_s)) break;
  }
  const agent::AgentCounters& c = (*node)->counters();
  spdlog::info("{} done: {} frames, {} skipped, {} bad world states, {} requests ({} ok)", name, c.frames.load(),
               c.frames_skipped.load(), c.bad_world_states.load(), c.requests.load(),
               (*node)->server().count(msg::RESPONSE_OK));
  if (!transport.traffic_json.empty()) (void)accounting::write_traffic_json((*bus)->meter(), name, transport.traffic_json);
  return 0;
}

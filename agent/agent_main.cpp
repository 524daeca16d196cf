// actformer_agent: one partner vehicle. The wiring: the simulator (a
// WorldFeed and simulated sensors, or simulated cameras and an ONNX
// backbone) feeds an AgentNode, which publishes AgentPose and answers
// QueryRequests.
//
//   actformer_agent --id 1 --scenario intersection

#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "agent/agent_node.h"
#include "common/accounting/traffic_report.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "common/pubsub/dds/transport_cli.h"
#include "common/pubsub/link_stats_publisher.h"
#include "common/vehicle/faulty_sensor_source.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/vehicle_sensors.h"
#include "sim_harness/sensors/world_feed.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"ActFormer-DDS partner agent"};
  agent::AgentOptions options;
  std::string scenario_name = sim::kDefaultScenario, model_path, backbone_kind = "sim", onnx_path;
  double linger_s = 3.0, no_world_exit_s = 300;
  app.add_option("--id", options.agent_id, "connected vehicle index of this agent (1..N-1; 0 is the ego)")->required();
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--model", model_path, "feature model file (default: built-in model)");
  app.add_option("--backbone", backbone_kind, "sim or onnx")->check(CLI::IsMember({"sim", "onnx"}));
  app.add_option("--onnx", onnx_path, "ONNX network for --backbone onnx");
  app.add_option("--ring", options.ring_frames, "frames of features to keep")->check(CLI::Range(1, 64));
  app.add_option("--egos", options.egos, "ego ids to open response topics for up front");
  app.add_option("--linger", linger_s, "seconds to keep serving after the last frame");
  app.add_option("--no-world-exit", no_world_exit_s, "exit with 3 when no frame arrived for this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  vehicle::ApplicationFaults faults;
  std::string noise_kind = "gauss";
  app.add_option("--pose-noise-m", faults.position_std_m, "application fault: std of the published pose's x and y error (m)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pose-noise-deg", faults.yaw_std_deg, "application fault: std of the published pose's yaw error (deg)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pose-noise-kind", noise_kind, "gauss or laplace")->check(CLI::IsMember({"gauss", "laplace"}));
  app.add_option("--pose-noise-seed", faults.seed, "seed of the pose noise (mixed with the agent id)");
  app.add_option("--answer-delay-frames", faults.delay_frames, "application fault: answer frame f with the frame captured k frames earlier")
      ->check(CLI::Range(0, 10));
  app.add_option("--clock-skew-ms", faults.clock_skew_ms, "application fault: shift published capture stamps by this much");
  pubsub::TransportOptions transport;
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  if (options.agent_id == 0 || options.agent_id >= static_cast<uint32_t>(scenario->connected().count())) {
    spdlog::error("--id {}: the scenario has partners 1..{}", options.agent_id, scenario->connected().count() - 1);
    return 2;
  }
  options.threaded = true;
  auto model = features::load_feature_model(model_path);
  if (!model.is_ok()) {
    spdlog::error("{}", model.status().message());
    return 2;
  }
  options.feature_model = model->name();
  options.feature_model_digest = model->digest;
  auto history = std::make_shared<sim::WorldHistory>();
  auto chosen = sim::make_vehicle_sensors(backbone_kind, onnx_path, *scenario, options.agent_id, history, *model);
  if (!chosen.is_ok()) {
    spdlog::error("{}", chosen.status().message());
    return 2;
  }
  std::shared_ptr<vehicle::SensorSource> sensors = *chosen;
  faults.noise = noise_kind == "laplace" ? vehicle::ApplicationFaults::Noise::kLaplace : vehicle::ApplicationFaults::Noise::kGaussian;
  faults.seed = faults.seed * 1000003 + options.agent_id;
  if (Status s = faults.validate(); !s.is_ok()) {
    spdlog::error("{}", s.message());
    return 2;
  }
  if (faults.any()) {
    spdlog::warn("agent_{}: application faults: pose noise {} m / {} deg ({}), answer delay {} frames, clock skew {} ms",
                 options.agent_id, faults.position_std_m, faults.yaw_std_deg, noise_kind, faults.delay_frames, faults.clock_skew_ms);
    sensors = std::make_shared<vehicle::FaultySensorSource>(sensors, faults);
  }
  auto transport_config = transport.resolve();
  if (!transport_config.is_ok()) {
    spdlog::error("{}", transport_config.status().message());
    return 2;
  }
  const std::string name = pubsub::agent_node_name(options.agent_id);
  auto bus = pubsub::DdsBus::create(name, *transport_config);
  if (!bus.is_ok()) {
    spdlog::error("{}", bus.status().to_string());
    return 2;
  }
  auto link_stats = pubsub::LinkStatsPublisher::create(**bus);
  if (link_stats.is_ok()) (*link_stats)->start();
  auto node = agent::AgentNode::create(**bus, options, sensors);
  if (!node.is_ok()) {
    spdlog::error("{}", node.status().message());
    return 2;
  }
  agent::AgentNode* agent_node = node->get();
  auto feed = sim::WorldFeed::create(**bus, *scenario, options.agent_id, history,
                                     [agent_node](const vehicle::FrameTick& tick) { agent_node->on_frame(tick); });
  if (!feed.is_ok()) {
    spdlog::error("{}", feed.status().message());
    return 2;
  }
  auto paths = pubsub::FramePathReport::create(**bus);  // after the node and the feed: stops first
  if (!paths.is_ok()) {
    spdlog::error("{}", paths.status().message());
    return 2;
  }
  (*node)->declare_paths(**paths);
  (*feed)->declare_paths(**paths);
  (*paths)->start();
  pubsub::install_stop_handlers();
  spdlog::info("{} up: scenario '{}', {} cameras", name, scenario->name(), scenario->rig().camera_size());
  auto last_frame_at = std::chrono::steady_clock::time_point::max();
  auto last_progress = std::chrono::steady_clock::now();
  uint64_t frames_seen = 0;
  int exit_code = 0;
  while (!pubsub::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (const uint64_t accepted = (*feed)->accepted(); accepted != frames_seen) {
      frames_seen = accepted;
      last_progress = std::chrono::steady_clock::now();
    } else if (no_world_exit_s > 0 && std::chrono::steady_clock::now() - last_progress > std::chrono::duration<double>(no_world_exit_s)) {
      spdlog::error("{}: no frame from the world for {} s; exiting", name, no_world_exit_s);
      exit_code = 3;
      break;
    }
    if ((*node)->saw_last_frame() && last_frame_at == std::chrono::steady_clock::time_point::max()) {
      last_frame_at = std::chrono::steady_clock::now();
    }
    if (std::chrono::steady_clock::now() - last_frame_at > std::chrono::duration<double>(linger_s)) break;
  }
  const agent::AgentCounters& c = (*node)->counters();
  spdlog::info("{} done: {} frames, {} skipped, {} bad world states, {} requests ({} ok), {} handler exceptions, "
               "{} callback exceptions, {} malformed samples, {} corrupt samples, {} requests from egos over the limit, {} stale requests dropped",
               name, c.frames.load(), c.frames_skipped.load(), (*feed)->rejected(), c.requests.load(),
               (*node)->server().count(msg::RESPONSE_OK), c.handler_exceptions.load(), (*bus)->callback_exceptions(),
               pubsub::malformed_samples_total(), pubsub::corrupt_samples_total(), c.dropped_unknown_ego.load(), c.stale_requests.load());
  if (!transport.traffic_json.empty()) (void)accounting::write_traffic_json((*bus)->meter(), name, transport.traffic_json);
  return exit_code;
}

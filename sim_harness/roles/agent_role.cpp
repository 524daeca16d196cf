#include "sim_harness/roles/agent_role.h"

#include <spdlog/spdlog.h>

#include "agent/agent_run.h"
#include "common/core/whole_file.h"
#include "common/pubsub/messages.h"

namespace actformer::roles {

AgentRole::~AgentRole() = default;

Result<std::unique_ptr<AgentRole>> AgentRole::create(const agent::AgentFlags& flags, const recording::AgentRecordingFlags& recording,
                                                     pubsub::DdsNode& dds, const sim::SimulatedVehicle& vehicle,
                                                     std::shared_ptr<vehicle::SensorSource> sensors) {
  std::unique_ptr<AgentRole> role(new AgentRole(flags, dds));
  agent::AgentOptions options = flags.options;
  auto faults = agent::application_faults(flags);
  if (!faults.is_ok()) return faults.status();
  options.threaded = true;
  options.feature_model = vehicle.model.name();
  options.feature_model_digest = vehicle.model.digest;
  // One clock for the capture stamps and the clock exchange: a clock fault is the whole agent's.
  auto clock = std::make_shared<const vehicle::VehicleClock>(faults->clock());
  options.clock_ns = [clock] { return clock->now_ns(); };
  if (recording.enabled()) {
    auto opened = recording::AgentRecording::open(recording, options.agent_id);
    if (!opened.is_ok()) return opened.status();
    role->recording_ = std::move(opened).value();
    sensors->keep_images(true);
    options.on_captured = [r = role->recording_.get()](const vehicle::FrameTick& tick, const vehicle::FrameFeatures& frame) {
      r->on_frame(tick, frame);
    };
    auto detected = dds.bus->subscribe(pubsub::topics::kDetections, [r = role->recording_.get()](const msg::Detections& d, const pubsub::SampleInfo&) {
      r->frame_done(d.frame_id());
    });
    if (!detected.is_ok()) return detected.status();
    role->detections_ = std::make_unique<pubsub::Subscription>(std::move(detected).value());
  }
  auto node = agent::AgentNode::create(*dds.bus, options, agent::with_faults(std::move(sensors), *faults, options.agent_id, clock));
  if (!node.is_ok()) return node.status();
  role->node_ = std::move(node).value();
  agent::AgentNode* agent_node = role->node_.get();
  auto wiring = sim::wire_world_feed(
      *dds.bus, vehicle, options.agent_id, [agent_node](const vehicle::FrameTick& tick) { agent_node->on_frame(tick); },
      [agent_node](pubsub::FramePathReport& report) { agent_node->declare_paths(report); });
  if (!wiring.is_ok()) return wiring.status();
  role->wiring_ = std::move(wiring).value();
  return role;
}

int AgentRole::serve() {
  const sim::WorldFeed* feed = wiring_.feed.get();
  return agent::serve_until_done(*node_, dds_.name,
                                 {flags_.linger_s, flags_.no_world_exit_s, [feed] { return feed->accepted(); }, pubsub::stop_requested});
}

std::string AgentRole::finish() {
  nlohmann::json stats = agent::agent_stats(*node_);
  stats["duplicate_copies"] = dds_.bus->duplicate_copies();
  if (recording_) {
    if (Status s = recording_->finish(); !s.is_ok()) spdlog::error("{}: recording: {}", dds_.name, s.message());
    stats["recording"] = recording_->stats();
  }
  if (!flags_.stats_path.empty()) {
    if (Status s = write_whole_file(flags_.stats_path, stats.dump(2) + "\n"); !s.is_ok()) spdlog::error("{}: {}", dds_.name, s.message());
  }
  return agent::agent_summary(*node_, wiring_.feed->rejected(), dds_.bus->callback_exceptions());
}

}  // namespace actformer::roles

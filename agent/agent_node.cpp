#include "agent/agent_node.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "common/config/scenario_loader.h"
#include "common/protocol/messages_io.h"

namespace actformer::agent {
namespace {

bool finite_actor(const msg::Actor& a) {
  for (double v : a.center()) if (!std::isfinite(v)) return false;
  for (double v : a.size()) if (!std::isfinite(v) || v <= 0) return false;
  return std::isfinite(a.yaw());
}

}  // namespace

AgentNode::AgentNode(pubsub::Bus& bus, AgentOptions options, std::unique_ptr<Backbone> backbone, sim::Town town)
    : bus_(bus),
      options_(std::move(options)),
      digest_(config::scenario_digest(options_.scenario)),
      backbone_(std::move(backbone)),
      town_(std::move(town)),
      renderer_(town_),
      rig_(config::camera_rig_of(options_.scenario)),
      camera_names_(config::camera_names_of(options_.scenario)),
      ring_(options_.ring_frames),
      server_(options_.agent_id) {}

AgentNode::~AgentNode() = default;

Result<std::unique_ptr<AgentNode>> AgentNode::create(pubsub::Bus& bus, AgentOptions options,
                                                     std::unique_ptr<Backbone> backbone) {
  if (options.ring_frames == 0) return Status::invalid_argument("the frame ring needs at least one frame");
  if (options.agent_id >= static_cast<uint32_t>(options.scenario.connected().count())) {
    return Status::invalid_argument("agent id " + std::to_string(options.agent_id) + " but the scenario has " +
                                    std::to_string(options.scenario.connected().count()) + " connected vehicles");
  }
  sim::Town town = sim::build_town(options.scenario.town(), options.scenario.seed());
  std::unique_ptr<AgentNode> node(new AgentNode(bus, std::move(options), std::move(backbone), std::move(town)));
  if (Status s = node->open(); !s.is_ok()) return s;
  return node;
}

Status AgentNode::open() {
  auto pose = bus_.publisher(pubsub::topics::kAgentPose);
  if (!pose.is_ok()) return pose.status();
  pose_writer_.emplace(std::move(pose).value());
  for (uint32_t ego : options_.egos) {
    if (response_writer(ego) == nullptr) return Status::transport("cannot open the response topic of ego " + std::to_string(ego));
  }
  if (options_.threaded) {
    perception_ = std::make_unique<Worker>(/*keep_latest=*/true);
    serving_ = std::make_unique<Worker>();
  }
  auto world = bus_.subscribe(pubsub::topics::kWorldState, [this](const msg::WorldState& s, const pubsub::SampleInfo&) {
    if (!perception_) return on_world_state(s);
    counters_.frames_skipped += perception_->post([this, s] { on_world_state(s); });
  });
  if (!world.is_ok()) return world.status();
  world_sub_.emplace(std::move(world).value());
  auto requests = bus_.subscribe(pubsub::topics::query_request_for(options_.agent_id),
                                 [this](const msg::QueryRequest& r, const pubsub::SampleInfo&) {
                                   if (!serving_) return on_request(r);
                                   serving_->post([this, r] { on_request(r); });
                                 });
  if (!requests.is_ok()) return requests.status();
  request_sub_.emplace(std::move(requests).value());
  return Status::ok();
}

Status AgentNode::check_world_state(const msg::WorldState& state) const {
  if (state.scenario_digest() != digest_) return Status::invalid_argument("WorldState is from another scenario (digest differs)");
  if (state.actors().size() <= options_.agent_id) return Status::invalid_argument("WorldState lacks this agent's vehicle");
  const msg::Actor& self = state.actors()[options_.agent_id];
  if (self.id() != options_.agent_id || !self.connected()) return Status::invalid_argument("actor " + std::to_string(options_.agent_id) + " is not this connected vehicle");
  for (const msg::Actor& a : state.actors()) {
    if (!finite_actor(a)) return Status::invalid_argument("actor " + std::to_string(a.id()) + " has a non-finite or empty box");
  }
  return Status::ok();
}

void AgentNode::on_world_state(const msg::WorldState& state) {
  if (Status s = check_world_state(state); !s.is_ok()) {
    ++counters_.bad_world_states;
    spdlog::warn("agent {}: frame {} ignored: {}", options_.agent_id, state.frame_id(), s.message());
    return;
  }
  std::vector<sim::ActorBox> actors;
  actors.reserve(state.actors().size());
  for (const msg::Actor& a : state.actors()) actors.push_back(sim::from_message(a));
  const geometry::Mat4 world_T_vehicle = sim::vehicle_pose_of(actors[options_.agent_id]);

  std::vector<sim::CameraBuffers> buffers;
  renderer_.render_rig(rig_, world_T_vehicle, actors, options_.agent_id, buffers);
  BackboneInput input;
  input.agent_id = options_.agent_id;
  input.frame_id = state.frame_id();
  input.actors = &actors;
  for (std::size_t i = 0; i < rig_.size(); ++i) {
    input.views.push_back({static_cast<uint32_t>(i), rig_[i], world_T_vehicle * rig_[i].vehicle_T_camera, &buffers[i]});
  }
  auto features = backbone_->run(input);
  if (!features.is_ok()) {
    spdlog::error("agent {}: backbone failed on frame {}: {}", options_.agent_id, state.frame_id(), features.status().message());
    return;
  }
  auto frame = std::make_shared<FrameFeatures>();
  frame->frame_id = state.frame_id();
  frame->capture_stamp_ns = state.sim_time_ns();
  frame->world_T_vehicle = world_T_vehicle;
  frame->cameras = std::move(features).value();
  ring_.push(frame);
  ++counters_.frames;
  if (Status s = pose_writer_->write(pose_message(*frame)); !s.is_ok()) spdlog::warn("agent {}: {}", options_.agent_id, s.message());
  if (state.last_frame()) saw_last_frame_ = true;
}

msg::AgentPose AgentNode::pose_message(const FrameFeatures& frame) const {
  msg::AgentPose pose;
  pose.agent_id(options_.agent_id);
  pose.frame_id(frame.frame_id);
  pose.capture_stamp_ns(frame.capture_stamp_ns);
  pose.world_T_vehicle(protocol::to_msg(frame.world_T_vehicle));
  std::vector<msg::CameraInfo> cameras;
  for (std::size_t i = 0; i < rig_.size(); ++i) {
    cameras.push_back(protocol::camera_info(static_cast<uint32_t>(i), camera_names_[i], rig_[i], backbone_->stride(),
                                            backbone_->served_channels(), msg::CODEC_FP16));
  }
  pose.cameras(std::move(cameras));
  return pose;
}

pubsub::Publisher<msg::FeatureResponse>* AgentNode::response_writer(uint32_t ego_id) {
  std::lock_guard lock(response_mutex_);
  auto& writer = response_writers_[ego_id];
  if (!writer) {
    auto opened = bus_.publisher(pubsub::topics::feature_response_for(ego_id));
    if (!opened.is_ok()) {
      response_writers_.erase(ego_id);
      spdlog::error("agent {}: {}", options_.agent_id, opened.status().message());
      return nullptr;
    }
    writer = std::make_unique<pubsub::Publisher<msg::FeatureResponse>>(std::move(opened).value());
  }
  return writer.get();
}

void AgentNode::on_request(const msg::QueryRequest& request) {
  ++counters_.requests;
  const msg::FeatureResponse response = server_.serve(request, ring_);
  pubsub::Publisher<msg::FeatureResponse>* writer = response_writer(request.ego_id());
  if (writer == nullptr) return;
  if (Status s = writer->write(response); !s.is_ok()) spdlog::warn("agent {}: {}", options_.agent_id, s.message());
}

}  // namespace actformer::agent

#pragma once
// The ego protocol fixture: an ego (all_hit, partners 1 and 2) on an
// in-process hub with a hand-driven clock and fake sensors; make_agent()
// adds a real agent node; run_frame() ticks every agent, then the ego, and
// lets 1 ms steps pass until the frame completes. InterceptedPartner is a
// real agent whose responses a test rewrites, drops, duplicates or corrupts
// part by part.

#include <gtest/gtest.h>

#include <functional>
#include <optional>

#include "agent/agent_node.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "ego/ego_node.h"
#include "tests/support/fake_vehicle.h"
#include "tests/support/wire_helpers.h"

namespace actformer::ego {

using actformer::testing::FakeSensors;
using actformer::testing::pose_at;

// The partners stand 12 m ahead and 12 m to the left of the ego.
inline geometry::Mat4 vehicle_pose(uint32_t id) { return id == 0 ? pose_at(3, 4, 0.2) : id == 1 ? pose_at(15, 4, 1.0) : pose_at(3, 16, -2.0); }

class EgoProtocol : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = *features::load_feature_model();
    ego_sensors_ = std::make_shared<FakeSensors>(0, vehicle_pose(0), model_);
    ego_ = make_ego(ego_bus_, base_options());
    ASSERT_TRUE(ego_);
  }

  EgoOptions base_options() {
    EgoOptions options;
    options.partners = {1, 2};
    options.grid = testing::grid_50();
    options.model = model_;
    options.mode = config::MODE_ALL_HIT;
    options.pose_deadline_ms = 100;
    options.frame_deadline_ms = 80;
    options.now_ns = [this] { return now_ns_; };
    return options;
  }

  std::unique_ptr<EgoNode> make_ego(pubsub::Bus& bus, EgoOptions options) {
    auto ego = EgoNode::create(bus, std::move(options), ego_sensors_);
    EXPECT_TRUE(ego.is_ok()) << ego.status().message();
    return ego.is_ok() ? std::move(ego).value() : nullptr;
  }

 public:
  std::unique_ptr<agent::AgentNode> make_agent(pubsub::Bus& bus, uint32_t id) { return make_agent(bus, id, model_); }
  // An agent whose features follow `model`, which it advertises.
  std::unique_ptr<agent::AgentNode> make_agent(pubsub::Bus& bus, uint32_t id, const features::FeatureModel& model) {
    agent::AgentOptions options;
    options.agent_id = id;
    options.feature_model = model.name();
    options.feature_model_digest = model.digest;
    auto node = agent::AgentNode::create(bus, options, std::make_shared<FakeSensors>(id, vehicle_pose(id), model));
    EXPECT_TRUE(node.is_ok());
    agents_.push_back(node->get());
    return std::move(node).value();
  }

 protected:
  // Ticks every agent, then the ego, with one frame; lets time pass in 1 ms
  // steps until the ego is done; returns the simulated milliseconds that took.
  double run_frame() {
    const int64_t start = now_ns_;
    const vehicle::FrameTick tick{frame_, static_cast<uint64_t>(frame_) * 200'000'000ull, false};
    for (agent::AgentNode* a : agents_) a->on_frame(tick);
    for (auto& hub : private_hubs_) hub->drain();
    hub_->drain();
    ego_->on_frame(tick);
    hub_->drain();
    for (int step = 0; step < 1000 && !ego_->idle(); ++step) {
      now_ns_ += 1'000'000;
      ego_->tick();
      hub_->drain();
    }
    EXPECT_TRUE(ego_->idle()) << "the frame never completed";
    ++frame_;
    return (now_ns_ - start) / 1e6;
  }

  std::string outcome_of(uint32_t agent) const {
    for (const auto& p : ego_->last_record().partners()) {
      if (p.agent_id() == agent) return p.outcome();
    }
    return "missing";
  }

  // The last frame's record of partner `agent` (a test failure if it has none).
  const config::PartnerOutcome& partner(uint32_t agent) const {
    for (const auto& p : ego_->last_record().partners()) {
      if (p.agent_id() == agent) return p;
    }
    ADD_FAILURE() << "no partner " << agent;
    return ego_->last_record().partners(0);
  }

  features::FeatureModel model_;
  std::shared_ptr<FakeSensors> ego_sensors_;
  int64_t now_ns_ = 1'000'000'000;
  uint64_t frame_ = 0;
  std::shared_ptr<pubsub::InProcessHub> hub_ = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus ego_bus_{"ego_0", hub_}, agent1_bus_{"agent_1", hub_};
  std::vector<agent::AgentNode*> agents_;  // ticked by run_frame
  std::vector<std::shared_ptr<pubsub::InProcessHub>> private_hubs_;  // drained after the agents' ticks
  std::unique_ptr<EgoNode> ego_;
};

// A real agent whose responses are rewritten on the way: it answers into a
// private hub that only the rewriter hears; its poses and the requests to
// it pass unchanged.
struct InterceptedPartner {
  InterceptedPartner(EgoProtocol& test, std::shared_ptr<pubsub::InProcessHub> public_hub, uint32_t id)
      : private_hub(std::make_shared<pubsub::InProcessHub>()),
        private_bus("agent_" + std::to_string(id), private_hub),
        tap("tap", private_hub),
        public_bus("agent_" + std::to_string(id), public_hub),
        requests_in(*tap.publisher(pubsub::topics::query_request_for(id))),
        poses_out(*public_bus.publisher(pubsub::topics::kAgentPose)),
        responses_out(*public_bus.publisher(pubsub::topics::feature_response_for(0))) {
    agent = test.make_agent(private_bus, id);
    pose_tap.emplace(*tap.subscribe(pubsub::topics::kAgentPose, [this](const msg::AgentPose& p, const pubsub::SampleInfo&) {
      (void)poses_out.write(p);
    }));
    response_tap.emplace(*tap.subscribe(pubsub::topics::feature_response_for(0), [this](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
      msg::FeatureResponse rewritten = r;
      if (rewrite) rewrite(rewritten);
      switch (fate ? fate(rewritten) : Fate::kForward) {
        case Fate::kForward: (void)responses_out.write(rewritten); break;
        case Fate::kDrop: break;
        case Fate::kDuplicate:
          (void)responses_out.write(rewritten);
          (void)responses_out.write(rewritten);
          break;
        case Fate::kCorrupt: {
          // One payload byte flipped on the way; the reader deserializes the
          // bytes as a DDS reader does, so the checksum drops the sample.
          const pubsub::TypeSupport& type = pubsub::type_support<msg::FeatureResponse>();
          std::vector<uint8_t> bytes = type.serialize(&rewritten);
          bytes[bytes.size() / 2] ^= 0x20;
          msg::FeatureResponse received;
          if (type.deserialize(bytes.data(), bytes.size(), &received)) (void)responses_out.write(received);
          break;
        }
      }
    }));
    request_tap.emplace(*public_bus.subscribe(pubsub::topics::query_request_for(id), [this](const msg::QueryRequest& q, const pubsub::SampleInfo&) {
      if (pass_request && !pass_request(q)) return;  // lost on the way
      (void)requests_in.write(q);
      private_hub->drain();
    }));
  }
  std::shared_ptr<pubsub::InProcessHub> private_hub;
  pubsub::InProcessBus private_bus, tap, public_bus;
  pubsub::Publisher<msg::QueryRequest> requests_in;
  pubsub::Publisher<msg::AgentPose> poses_out;
  pubsub::Publisher<msg::FeatureResponse> responses_out;
  std::unique_ptr<agent::AgentNode> agent;
  std::optional<pubsub::Subscription> pose_tap, response_tap, request_tap;
  std::function<void(msg::FeatureResponse&)> rewrite;
  // What happens to each part after the rewrite (default: forwarded).
  enum class Fate { kForward, kDrop, kDuplicate, kCorrupt };
  std::function<Fate(const msg::FeatureResponse&)> fate;
  std::function<bool(const msg::QueryRequest&)> pass_request;  // false: the request never reaches the agent
};

}  // namespace actformer::ego

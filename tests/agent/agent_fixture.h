#pragma once
// An agent on the in-process bus, fed by a real World through the
// simulator's wiring (WorldFeed + SimulatedSensors, as agent_main does),
// seen from an ego bus: the ego side captures poses and responses (the
// parts of each answer, and the answer they make up).

#include <gtest/gtest.h>

#include <map>
#include <optional>

#include "agent/agent_node.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "sim_harness/sensors/world_feed.h"

namespace actformer::testing {

class AgentFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = sim::load_scenario("intersection");
    ASSERT_TRUE(loaded.is_ok());
    scenario_ = *loaded;
    scenario_.mutable_rig()->set_image_width(160);
    scenario_.mutable_rig()->set_image_height(96);
    auto world = sim::World::create(scenario_);
    ASSERT_TRUE(world.is_ok());
    world_.emplace(std::move(world).value());
    auto model = features::load_feature_model();
    ASSERT_TRUE(model.is_ok());
    model_ = *model;

    agent::AgentOptions options;
    options.agent_id = 1;
    options.ring_frames = 2;
    auto history = std::make_shared<sim::WorldHistory>();
    auto node = agent::AgentNode::create(agent_bus_, options, std::make_shared<sim::SimulatedSensors>(scenario_, 1, history, model_));
    ASSERT_TRUE(node.is_ok()) << node.status().message();
    node_ = std::move(node).value();
    auto feed = sim::WorldFeed::create(agent_bus_, scenario_, 1, history,
                                       [this](const vehicle::FrameTick& tick) { node_->on_frame(tick); });
    ASSERT_TRUE(feed.is_ok()) << feed.status().message();
    feed_ = std::move(feed).value();

    auto world_pub = world_bus_.publisher(pubsub::topics::kWorldState);
    ASSERT_TRUE(world_pub.is_ok());
    world_pub_.emplace(std::move(world_pub).value());
    auto requests = ego_bus_.publisher(pubsub::topics::query_request_for(1));
    ASSERT_TRUE(requests.is_ok());
    request_pub_.emplace(std::move(requests).value());
    auto poses = ego_bus_.subscribe(pubsub::topics::kAgentPose, [this](const msg::AgentPose& p, const pubsub::SampleInfo&) {
      poses_[p.frame_id()] = p;
    });
    auto responses = ego_bus_.subscribe(pubsub::topics::feature_response_for(0),
                                        [this](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
                                          parts_[r.request_id()].push_back(r);
                                          // The answer: the first part, with every part's cameras in order.
                                          auto [it, first] = responses_.try_emplace(r.request_id(), r);
                                          if (!first) {
                                            for (const msg::CameraFeatures& c : r.cameras()) it->second.cameras().push_back(c);
                                          }
                                        });
    ASSERT_TRUE(poses.is_ok() && responses.is_ok());
    pose_sub_.emplace(std::move(poses).value());
    response_sub_.emplace(std::move(responses).value());
  }

  // Publishes the current world frame and advances the world.
  uint64_t publish_frame() {
    const uint64_t frame = world_->frame_id();
    EXPECT_TRUE(world_pub_->write(world_->to_message()).is_ok());
    hub_->drain();
    world_->step();
    return frame;
  }

  const msg::FeatureResponse& ask(const msg::QueryRequest& request) {
    EXPECT_TRUE(request_pub_->write(request).is_ok());
    hub_->drain();
    EXPECT_EQ(responses_.count(request.request_id()), 1u) << "no response to request " << request.request_id();
    return responses_[request.request_id()];
  }

  config::Scenario scenario_;
  std::optional<sim::World> world_;
  features::FeatureModel model_;
  std::shared_ptr<pubsub::InProcessHub> hub_ = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus world_bus_{"world", hub_}, agent_bus_{"agent_1", hub_}, ego_bus_{"ego_0", hub_};
  std::unique_ptr<agent::AgentNode> node_;
  std::unique_ptr<sim::WorldFeed> feed_;
  std::optional<pubsub::Publisher<msg::WorldState>> world_pub_;
  std::optional<pubsub::Publisher<msg::QueryRequest>> request_pub_;
  std::optional<pubsub::Subscription> pose_sub_, response_sub_;
  std::map<uint64_t, msg::AgentPose> poses_;
  std::map<uint64_t, msg::FeatureResponse> responses_;           // by request: the parts merged (the first's header)
  std::map<uint64_t, std::vector<msg::FeatureResponse>> parts_;  // by request: the parts as they arrived
};

}  // namespace actformer::testing

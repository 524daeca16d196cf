// The ego's protocol over the in-process transport with a hand-driven clock:
// a silent partner costs at most the deadline per frame; a dead partner (no
// pose) at most the pose deadline plus that; garbage is rejected by reason
// and the frame still completes.

#include <gtest/gtest.h>

#include "agent/agent_node.h"
#include "agent/simulated_backbone.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "ego/ego_node.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::ego {
namespace {

class EgoProtocol : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = *sim::load_scenario("intersection");
    scenario_.mutable_connected()->set_count(3);
    while (scenario_.connected().spawn_size() > 3) scenario_.mutable_connected()->mutable_spawn()->RemoveLast();
    scenario_.mutable_rig()->set_image_width(160);
    scenario_.mutable_rig()->set_image_height(96);
    world_.emplace(*sim::World::create(scenario_));
    model_ = *features::load_feature_model();

    EgoOptions options;
    options.scenario = scenario_;
    options.model = model_;
    options.mode = Mode::kAllHit;
    options.pose_deadline_ms = 100;
    options.frame_deadline_ms = 80;
    options.now_ns = [this] { return now_ns_; };
    auto ego = EgoNode::create(ego_bus_, options, std::make_unique<agent::SimulatedBackbone>(model_));
    ASSERT_TRUE(ego.is_ok()) << ego.status().message();
    ego_ = std::move(ego).value();
    world_pub_.emplace(*world_bus_.publisher(pubsub::topics::kWorldState));
  }


 public:
  std::unique_ptr<agent::AgentNode> make_agent(pubsub::Bus& bus, uint32_t id) {
    agent::AgentOptions options;
    options.agent_id = id;
    options.scenario = scenario_;
    auto node = agent::AgentNode::create(bus, options, std::make_unique<agent::SimulatedBackbone>(model_));
    EXPECT_TRUE(node.is_ok());
    return std::move(node).value();
  }

 protected:
  // Publishes one frame, then lets time pass in 1 ms steps until the ego is
  // done; returns the simulated milliseconds that took.
  double run_frame() {
    const int64_t start = now_ns_;
    EXPECT_TRUE(world_pub_->write(world_->to_message()).is_ok());
    hub_->drain();
    for (int step = 0; step < 1000 && !ego_->idle(); ++step) {
      now_ns_ += 1'000'000;
      ego_->tick();
      hub_->drain();
    }
    EXPECT_TRUE(ego_->idle()) << "the frame never completed";
    world_->step();
    return (now_ns_ - start) / 1e6;
  }

  std::string outcome_of(uint32_t agent) const {
    for (const auto& p : ego_->last_record().partners()) {
      if (p.agent_id() == agent) return p.outcome();
    }
    return "missing";
  }

  config::Scenario scenario_;
  std::optional<sim::World> world_;
  features::FeatureModel model_;
  int64_t now_ns_ = 1'000'000'000;
  std::shared_ptr<pubsub::InProcessHub> hub_ = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus world_bus_{"world", hub_}, ego_bus_{"ego_0", hub_}, agent1_bus_{"agent_1", hub_};
  std::unique_ptr<EgoNode> ego_;
  std::optional<pubsub::Publisher<msg::WorldState>> world_pub_;
};

TEST_F(EgoProtocol, MlpSelectorDrivesActiveRequests) {
  EgoOptions options;
  options.scenario = scenario_;
  options.model = model_;
  options.mode = Mode::kActive;
  options.eps = 0.5;
  options.mlp = selection::ActiveMlp::random(model_.channels(), 64, 32, true, 21);
  options.now_ns = [this] { return now_ns_; };
  pubsub::InProcessBus mlp_ego_bus{"ego_0", hub_};
  ego_.reset();  // one ego on the hub
  auto ego = EgoNode::create(mlp_ego_bus, options, std::make_unique<agent::SimulatedBackbone>(model_));
  ASSERT_TRUE(ego.is_ok()) << ego.status().message();
  ego_ = std::move(ego).value();
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  run_frame();
  const config::FrameRecord& r = ego_->last_record();
  EXPECT_EQ(r.mode(), "active");
  EXPECT_GT(r.n_act_partners(), 0u);
  EXPECT_LT(r.n_act_partners(), r.n_ori_partners()) << "random weights at eps 0.5 should drop some pairs";
  for (const auto& p : r.partners()) EXPECT_TRUE(p.outcome() == "ok" || p.outcome() == "not_asked") << p.outcome();

  options.mlp = selection::ActiveMlp::random(100, 64, 32, true, 21);  // query_dim must equal the model's channels
  EXPECT_FALSE(EgoNode::create(mlp_ego_bus, options, std::make_unique<agent::SimulatedBackbone>(model_)).is_ok());
  ego_.reset();  // before mlp_ego_bus goes
}

TEST_F(EgoProtocol, BothPartnersAnswerWithoutWaitingForDeadlines) {
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  EXPECT_LE(run_frame(), 1.0);
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_GT(ego_->last_record().n_act_partners(), 0u);
  EXPECT_GT(ego_->last_record().detections_size(), 0);
}

// A real agent on a private hub: it hears the world and publishes its poses
// to the public hub, but never hears the requests (a partner that went silent).
struct SilentPartner {
  SilentPartner(EgoProtocol& test, std::shared_ptr<pubsub::InProcessHub> public_hub, uint32_t id)
      : private_hub(std::make_shared<pubsub::InProcessHub>()),
        private_bus("agent_" + std::to_string(id), private_hub),
        tap("tap", private_hub),
        public_bus("agent_" + std::to_string(id), public_hub),
        world_in(*tap.publisher(pubsub::topics::kWorldState)),
        poses_out(*public_bus.publisher(pubsub::topics::kAgentPose)) {
    agent = test.make_agent(private_bus, id);
    pose_tap.emplace(*tap.subscribe(pubsub::topics::kAgentPose, [this](const msg::AgentPose& p, const pubsub::SampleInfo&) {
      if (forward_poses) (void)poses_out.write(p);
    }));
    world_tap.emplace(*public_bus.subscribe(pubsub::topics::kWorldState, [this](const msg::WorldState& s, const pubsub::SampleInfo&) {
      (void)world_in.write(s);
      private_hub->drain();
    }));
  }
  std::shared_ptr<pubsub::InProcessHub> private_hub;
  pubsub::InProcessBus private_bus, tap, public_bus;
  pubsub::Publisher<msg::WorldState> world_in;
  pubsub::Publisher<msg::AgentPose> poses_out;
  std::unique_ptr<agent::AgentNode> agent;
  std::optional<pubsub::Subscription> pose_tap, world_tap;
  bool forward_poses = true;
};

TEST_F(EgoProtocol, SilentPartnerCostsAtMostTheDeadline) {
  auto a1 = make_agent(agent1_bus_, 1);
  SilentPartner a2(*this, hub_, 2);
  const double ms = run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "timeout");
  EXPECT_LE(ms, 80.0 + 1.0);
  EXPECT_LE(ego_->last_record().latency().total_ms(), 80.0 + 1.0);
  // Next frame agent 2 sends no pose either: the pose deadline, then nothing to wait for.
  a2.forward_poses = false;
  const double dead_ms = run_frame();
  EXPECT_EQ(outcome_of(2), "no_pose");
  EXPECT_LE(dead_ms, 100.0 + 1.0);
  EXPECT_EQ(ego_->counters().partner_outcomes.at("timeout"), 1u);
  EXPECT_EQ(ego_->counters().partner_outcomes.at("no_pose"), 1u);
}

TEST_F(EgoProtocol, GarbageIsRejectedByReasonAndTheFrameCompletes) {
  // Agent 2 is real but its responses are intercepted and corrupted on the way.
  // Agent 2 answers into a private hub that only the corrupter hears.
  auto private_hub_ptr = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus agent2_private{"agent_2", private_hub_ptr}, tap{"tap", private_hub_ptr};
  pubsub::InProcessBus agent2_public{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_private, 2);
  auto world_private = *tap.publisher(pubsub::topics::kWorldState);
  auto requests_private = *tap.publisher(pubsub::topics::query_request_for(2));
  auto poses_public = *agent2_public.publisher(pubsub::topics::kAgentPose);
  auto responses_public = *agent2_public.publisher(pubsub::topics::feature_response_for(0));
  std::function<void(msg::FeatureResponse&)> corrupt;
  auto pose_tap = *tap.subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) { (void)poses_public.write(p); });
  auto response_tap = *tap.subscribe(pubsub::topics::feature_response_for(0), [&](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
    msg::FeatureResponse bad = r;
    corrupt(bad);
    (void)responses_public.write(bad);
  });
  auto request_tap = *agent2_public.subscribe(pubsub::topics::query_request_for(2), [&](const msg::QueryRequest& q, const pubsub::SampleInfo&) {
    (void)requests_private.write(q);
    private_hub_ptr->drain();
  });
  auto world_tap = *agent2_public.subscribe(pubsub::topics::kWorldState, [&](const msg::WorldState& s, const pubsub::SampleInfo&) {
    (void)world_private.write(s);
    private_hub_ptr->drain();
  });

  struct Case {
    std::function<void(msg::FeatureResponse&)> corrupt;
    std::string outcome;
  };
  const std::vector<Case> cases = {
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].payload().pop_back();
         r.cameras(cams);
       },
       "rejected:bad_payload"},
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].validity()[0] ^= 0x01;
         r.cameras(cams);
       },
       "rejected:validity_mismatch"},
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].codec(msg::CODEC_FP32);
         std::vector<uint8_t> nan_bytes(cams[0].payload().size() * 2, 0xff);  // fp16 -> fp32 sizes, all NaN
         cams[0].payload(nan_bytes);
         r.cameras(cams);
       },
       "rejected:bad_payload"},
      {[](msg::FeatureResponse& r) { r.frame_id(r.frame_id() + 1); }, "rejected:frame_mismatch"},
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].camera_id(99);
         r.cameras(cams);
       },
       "rejected:unexpected_camera"},
      {[](msg::FeatureResponse& r) { r.request_id(r.request_id() + 1000); }, "timeout"},  // stray: not ours
  };
  for (const Case& c : cases) {
    corrupt = c.corrupt;
    const double ms = run_frame();
    EXPECT_EQ(outcome_of(1), "ok");
    EXPECT_EQ(outcome_of(2), c.outcome);
    if (c.outcome != "timeout") {
      EXPECT_LE(ms, 1.0) << c.outcome << ": the frame should not wait for the deadline";
    }
  }
  EXPECT_EQ(ego_->counters().stray_responses, 1u);
}

}  // namespace
}  // namespace actformer::ego

// The ego's protocol over the in-process transport with a hand-driven clock
// and fake sensors: no world, no simulator, no ground truth. A silent
// partner costs at most the deadline per frame; a dead partner (no pose) at
// most the pose deadline plus that; garbage is rejected by reason and the
// frame still completes; the receive budget caps what all partners are
// asked for together.

#include <set>

#include "ego/byte_budget.h"
#include "ego/ego_run.h"
#include "tests/ego/ego_protocol_fixture.h"

namespace actformer::ego {
namespace {

TEST_F(EgoProtocol, MlpSelectorDrivesActiveRequests) {
  EgoOptions options = base_options();
  options.mode = config::MODE_ACTIVE;
  options.selector.eps = 0.5;
  options.selector.head = selection::ActiveMlp::random(model_.channels(), 64, 32, true, 21);
  pubsub::InProcessBus mlp_ego_bus{"ego_0", hub_};
  ego_.reset();  // one ego on the hub
  ego_ = make_ego(mlp_ego_bus, options);
  ASSERT_TRUE(ego_);
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  run_frame();
  const config::FrameRecord& r = ego_->last_record();
  EXPECT_EQ(r.mode(), "active");
  EXPECT_GT(r.n_act_partners(), 0u);
  EXPECT_LT(r.n_act_partners(), r.n_ori_partners()) << "random weights at eps 0.5 should drop some pairs";
  for (const auto& p : r.partners()) EXPECT_TRUE(p.outcome() == "ok" || p.outcome() == "not_asked") << p.outcome();

  options.selector.head = selection::ActiveMlp::random(100, 64, 32, true, 21);  // query_dim must equal the model's channels
  EXPECT_FALSE(EgoNode::create(mlp_ego_bus, options, ego_sensors_).is_ok());
  ego_.reset();  // before mlp_ego_bus goes
}

// What the kept pairs of every partner camera cost together (byte_budget.h).
struct KeptCost final : FrameObserver {
  explicit KeptCost(int channels) : channels(channels) {}
  void on_frame(const FrameResult& result, config::FrameRecord&) override {
    bytes = 0;
    asked_agents.clear();
    for (const CameraSelection& sel : result.selections) {
      for (uint8_t valid : sel.kept_ref_valid) bytes += pair_cost_bytes(valid, result.grid.n_ref, channels, 2);
      if (!sel.kept_cells.empty()) asked_agents.insert(sel.camera.agent_id);
    }
  }
  int channels;
  std::size_t bytes = 0;
  std::set<uint32_t> asked_agents;
};

TEST_F(EgoProtocol, TheReceiveBudgetCapsWhatAllPartnersAreAskedForTogether) {
  EgoOptions options = base_options();
  options.mode = config::MODE_ACTIVE;
  options.selector.eps = 1e-3;
  options.selector.head = selection::ActiveMlp::random(model_.channels(), 64, 32, true, 21);
  auto cost = std::make_shared<KeptCost>(model_.channels());
  options.observers = {cost};
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  std::size_t unbudgeted = 0;
  uint64_t unbudgeted_pairs = 0;
  {
    pubsub::InProcessBus bus{"ego_0", hub_};
    ego_.reset();
    ego_ = make_ego(bus, options);
    ASSERT_TRUE(ego_);
    run_frame();
    unbudgeted = cost->bytes;
    unbudgeted_pairs = ego_->last_record().n_act_partners();
    ASSERT_EQ(cost->asked_agents.size(), 2u) << "both partners worth asking, unbudgeted";
    ego_.reset();
  }
  options.receive_budget_bytes = unbudgeted / 3;
  pubsub::InProcessBus bus{"ego_0", hub_};
  ego_ = make_ego(bus, options);
  ASSERT_TRUE(ego_);
  run_frame();
  EXPECT_LE(cost->bytes, options.receive_budget_bytes);
  EXPECT_GT(cost->bytes, options.receive_budget_bytes / 2) << "the budget is filled, not emptied";
  EXPECT_LT(ego_->last_record().n_act_partners(), unbudgeted_pairs);
  for (const auto& p : ego_->last_record().partners()) EXPECT_TRUE(p.outcome() == "ok" || p.outcome() == "not_asked") << p.outcome();
  ego_.reset();  // before bus goes
}

TEST_F(EgoProtocol, BothPartnersAnswerWithoutWaitingForDeadlines) {
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  EXPECT_LE(run_frame(), 1.0);
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_GT(ego_->last_record().n_act_partners(), 0u);
  EXPECT_EQ(ego_->last_record().ground_truth_size(), 0) << "the ego alone knows no ground truth";
  EXPECT_EQ(ego_->counters().frames, 1u);
}

// A real agent on a private hub: its poses are forwarded to the public hub,
// but it never hears the requests (a partner that went silent).
struct SilentPartner {
  SilentPartner(EgoProtocol& test, std::shared_ptr<pubsub::InProcessHub> public_hub, uint32_t id)
      : private_hub(std::make_shared<pubsub::InProcessHub>()),
        private_bus("agent_" + std::to_string(id), private_hub),
        tap("tap", private_hub),
        public_bus("agent_" + std::to_string(id), public_hub),
        poses_out(*public_bus.publisher(pubsub::topics::kAgentPose)) {
    agent = test.make_agent(private_bus, id);
    pose_tap.emplace(*tap.subscribe(pubsub::topics::kAgentPose, [this](const msg::AgentPose& p, const pubsub::SampleInfo&) {
      if (forward_poses) (void)poses_out.write(p);
    }));
  }
  std::shared_ptr<pubsub::InProcessHub> private_hub;
  pubsub::InProcessBus private_bus, tap, public_bus;
  pubsub::Publisher<msg::AgentPose> poses_out;
  std::unique_ptr<agent::AgentNode> agent;
  std::optional<pubsub::Subscription> pose_tap;
  bool forward_poses = true;
};

TEST_F(EgoProtocol, SilentPartnerCostsAtMostTheDeadline) {
  auto a1 = make_agent(agent1_bus_, 1);
  SilentPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);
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
  EXPECT_EQ(ego_->counters().frame_outcomes.at("timeout"), 1u);
  EXPECT_EQ(ego_->counters().frame_outcomes.at("no_pose"), 1u);
}

// A partner without a pose for absent_after_frames frames in a row is
// waited for only a tenth of the pose deadline; its first pose back is used.
TEST_F(EgoProtocol, AnAbsentPartnerStopsCostingThePoseDeadlineAndIsHeardWhenBack) {
  auto a1 = make_agent(agent1_bus_, 1);
  SilentPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);
  a2.forward_poses = false;
  for (int f = 0; f < 3; ++f) {
    EXPECT_GE(run_frame(), 100.0) << "frame " << f << ": not yet absent, the whole pose deadline";
    EXPECT_EQ(outcome_of(2), "no_pose");
  }
  const double absent_ms = run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "no_pose");
  EXPECT_GE(absent_ms, 10.0);
  EXPECT_LT(absent_ms, 100.0) << "an absent partner still cost the whole pose deadline";
  a2.forward_poses = true;  // back: its pose is there when the frame starts
  run_frame();
  EXPECT_NE(outcome_of(2), "no_pose");
}

TEST_F(EgoProtocol, GarbageIsRejectedByReasonAndTheFrameCompletes) {
  // Agent 2 is real but its responses are corrupted on the way.
  auto a1 = make_agent(agent1_bus_, 1);
  InterceptedPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);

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
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].codec(static_cast<msg::FeatureCodec>(7));  // once: SIGSEGV in the int8 path
         r.cameras(cams);
       },
       "rejected:unknown_codec"},
      {[](msg::FeatureResponse& r) {
         auto cams = r.cameras();
         cams[0].layout(static_cast<msg::PayloadLayout>(9));
         r.cameras(cams);
       },
       "rejected:unknown_layout"},
      {[](msg::FeatureResponse& r) { r.status(static_cast<msg::ResponseStatus>(99)); }, "error:unknown"},
      {[](msg::FeatureResponse& r) { r.request_id(r.request_id() + 1000); }, "timeout"},  // stray: not ours
  };
  uint64_t strays = 0;
  for (const Case& c : cases) {
    a2.rewrite = c.corrupt;
    const double ms = run_frame();
    EXPECT_EQ(outcome_of(1), "ok");
    EXPECT_EQ(outcome_of(2), c.outcome);
    for (const auto& p : ego_->last_record().partners()) {
      if (p.agent_id() != 2) continue;
      // Not ours: every part of the first ask and of each re-ask (all answered the same way) is a stray.
      if (c.outcome == "timeout") strays += (1 + p.reasks()) * p.cameras_asked();
      // Refused at the first part, the frame ends: the others arrive after it, strays too.
      else strays += p.cameras_asked() - 1;
    }
    if (c.outcome != "timeout") {
      EXPECT_LE(ms, 1.0) << c.outcome << ": the frame should not wait for the deadline";
    }
  }
  EXPECT_GT(strays, 0u);
  EXPECT_EQ(ego_->counters().stray_responses, strays);
  // The newest of them are kept, with who sent them and when (bounded).
  ASSERT_EQ(ego_->counters().recent_strays.size(), std::min<uint64_t>(strays, kRecentStrays));
  for (const StrayResponse& s : ego_->counters().recent_strays) {
    EXPECT_EQ(s.agent_id, 2u);
    EXPECT_GT(s.arrived_ns, 0);
  }
}

TEST_F(EgoProtocol, ForgedFarFuturePosesDoNotSilenceAPartner) {
  // Once: eight well-formed poses of agent 1 with frame ids near 2^62 filled
  // its 8-entry history (largest ids kept) and agent 1 was "no_pose" for
  // the rest of the run.
  pubsub::InProcessBus agent2_bus{"agent_2", hub_}, forger{"agent_1", hub_};  // under its own name: forged ids are dropped
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  run_frame();
  ASSERT_EQ(outcome_of(1), "ok");
  msg::AgentPose forged;
  auto real = *forger.subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) {
    if (p.agent_id() == 1) forged = p;
  });
  run_frame();
  auto poses = *forger.publisher(pubsub::topics::kAgentPose);
  for (uint64_t k = 0; k < 8; ++k) {
    forged.frame_id((1ull << 62) + k);
    ASSERT_TRUE(poses.write(forged).is_ok());
  }
  hub_->drain();
  EXPECT_EQ(ego_->counters().pose_rejections.at("pose_out_of_window"), 8u);
  // The stats keep per-pose rejections apart from per-frame outcomes, and
  // (for one release) the old merged key.
  const nlohmann::json stats = ego_stats(*ego_);
  EXPECT_EQ(stats["pose_rejections"]["pose_out_of_window"], 8u);
  EXPECT_FALSE(stats["frame_outcomes"].contains("pose_out_of_window"));
  EXPECT_EQ(stats["partner_outcomes"]["pose_out_of_window"], 8u);
  for (const auto& [label, count] : stats["frame_outcomes"].items()) EXPECT_EQ(stats["partner_outcomes"][label], count) << label;
  for (int f = 0; f < 5; ++f) {
    run_frame();
    EXPECT_EQ(outcome_of(1), "ok") << "frame " << f << " after the forgery";
    EXPECT_EQ(outcome_of(2), "ok");
  }
}

TEST_F(EgoProtocol, PartnersContributeAgainRightAfterAWorldRestart) {
  // Once: after frame ids went backwards the history kept the old, larger
  // ids; new poses were evicted and partners were "no_pose" for ~17 s.
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  frame_ = 500;
  for (int f = 0; f < 10; ++f) run_frame();
  frame_ = 0;  // the world restarts
  const double ms = run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_LE(ms, 1.0) << "the restarted frame must not wait for a pose deadline";
  EXPECT_EQ(ego_->counters().world_restarts, 1u);
  run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
}

TEST_F(EgoProtocol, AnEmptyWholeMapResponseIsNotOk) {
  // Once: an OK feature_map response with zero cameras counted as "ok".
  EgoOptions options = base_options();
  options.mode = config::MODE_FEATURE_MAP;
  pubsub::InProcessBus ego_bus{"ego_0", hub_};
  ego_.reset();
  ego_ = make_ego(ego_bus, options);
  ASSERT_TRUE(ego_);
  InterceptedPartner a1(*this, hub_, 1);
  a1.rewrite = [](msg::FeatureResponse& r) { r.cameras({}); };
  private_hubs_.push_back(a1.private_hub);
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a2 = make_agent(agent2_bus, 2);
  run_frame();
  EXPECT_EQ(outcome_of(1), "rejected:missing_camera");
  EXPECT_EQ(outcome_of(2), "ok");
  ego_.reset();  // before ego_bus goes
}

}  // namespace
}  // namespace actformer::ego

// Who a partner is and what its features are, at the ego (in process):
// poses and responses count only from the agent they name; each partner is
// decoded with the feature model it advertises, or refused by reason; single
// mode asks nobody while partners are present.

#include "tests/ego/ego_protocol_fixture.h"

namespace actformer::ego {
namespace {

features::FeatureModel other_model() {
  config::FeatureModel config;
  config.set_name("other");
  config.set_channels(32);
  config.set_embedding_seed(11);
  return *features::make_feature_model(config, "test");
}

TEST_F(EgoProtocol, APartnerIsDecodedWithTheModelItAdvertises) {
  const features::FeatureModel other = other_model();
  ASSERT_NE(other.digest, model_.digest);
  EgoOptions options = base_options();
  options.partner_models = {other};
  pubsub::InProcessBus ego_bus{"ego_0", hub_}, agent2_bus{"agent_2", hub_};
  ego_.reset();  // one ego on the hub
  ego_ = make_ego(ego_bus, options);
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2, other);  // 32 channels, another embedding
  run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "ok") << "agent 2's 32-channel features were not decoded with its model";
  EXPECT_EQ(ego_->counters().pose_rejections.count("feature_model_mismatch"), 0u);
  ego_.reset();  // before ego_bus goes
}

TEST_F(EgoProtocol, APartnerWhoseModelTheEgoLacksIsRefusedByReason) {
  // The ego's own model's name, another embedding: the digest tells them apart.
  config::FeatureModel config;
  config.set_embedding_seed(8);
  const features::FeatureModel impostor = *features::make_feature_model(config, "test");
  ASSERT_EQ(impostor.name(), model_.name());
  ASSERT_NE(impostor.digest, model_.digest);
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2, impostor);
  run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "no_pose") << "features of another embedding were decoded with the ego's";
  EXPECT_GE(ego_->counters().pose_rejections.at("feature_model_mismatch"), 1u);
}

TEST_F(EgoProtocol, SingleModeAsksNobodyWhilePartnersArePresent) {
  // The end-to-end run starts no agents in single mode, so its zero bytes
  // prove nothing; here the partners are up and announcing.
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  run_frame();  // the all_hit ego of the fixture: the control
  const uint64_t asked = a1->counters().requests + a2->counters().requests;
  ASSERT_GT(asked, 0u);
  EgoOptions options = base_options();
  options.mode = config::MODE_SINGLE;
  pubsub::InProcessBus single_bus{"ego_0", hub_};
  ego_.reset();
  ego_ = make_ego(single_bus, options);
  for (int f = 0; f < 3; ++f) run_frame();
  EXPECT_EQ(a1->counters().requests + a2->counters().requests, asked) << "single mode sent requests";
  EXPECT_EQ(ego_->last_record().n_act_partners(), 0u);
  ego_.reset();  // before single_bus goes
}

TEST_F(EgoProtocol, PosesAndResponsesWrittenUnderAnotherAgentsIdAreDropped) {
  // agent_1's node writes as agent 2: a pose that would be rejected as bad
  // if read, and an error response that would be taken if read, written
  // before agent 2 answers (its subscription comes first).
  pubsub::InProcessBus mallory{"agent_1", hub_}, agent2_bus{"agent_2", hub_};
  auto forged_responses = *mallory.publisher(pubsub::topics::feature_response_for(0));
  auto forged_poses = *mallory.publisher(pubsub::topics::kAgentPose);
  auto eavesdrop = *mallory.subscribe(pubsub::topics::query_request_for(2), [&](const msg::QueryRequest& q, const pubsub::SampleInfo&) {
    msg::FeatureResponse r;
    r.agent_id(2);
    r.request_id(q.request_id());
    r.frame_id(q.frame_id());
    r.status(msg::RESPONSE_FRAME_EVICTED);
    (void)forged_responses.write(r);
  });
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  msg::AgentPose bad;
  bad.agent_id(2);
  bad.frame_id(frame_);
  ASSERT_TRUE(forged_poses.write(bad).is_ok());
  run_frame();
  EXPECT_EQ(outcome_of(2), "ok") << "a response written by agent_1 was taken for agent 2's";
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(ego_->counters().pose_rejections.count("bad_pose"), 0u) << "a pose written by agent_1 was read as agent 2's";
  EXPECT_EQ(ego_->counters().forged_samples, 2u);
}

}  // namespace
}  // namespace actformer::ego

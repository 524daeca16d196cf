// Stage times in the frame records: the agent's AgentTiming reaches the
// record as reported, an implausible one (NaN, negative, huge) is left out
// and counted while the features are still used, and the ego's own stages
// follow its clock.

#include "tests/ego/ego_protocol_fixture.h"

#include <cmath>
#include <limits>

namespace actformer::ego {
namespace {

msg::AgentTiming timing(float render, float backbone, float pose, float queue, float serve) {
  msg::AgentTiming t;
  t.render_ms(render);
  t.backbone_ms(backbone);
  t.pose_publish_ms(pose);
  t.queue_ms(queue);
  t.serve_ms(serve);
  return t;
}

TEST_F(EgoProtocol, RecordsCarryTheAgentsStageTimes) {
  auto a1 = make_agent(agent1_bus_, 1);
  InterceptedPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);
  a2.rewrite = [](msg::FeatureResponse& r) { r.timing(timing(1.5f, 2.5f, 0.5f, 3.0f, 4.0f)); };
  run_frame();
  const config::PartnerOutcome& p2 = partner(2);
  EXPECT_EQ(p2.outcome(), "ok");
  EXPECT_FLOAT_EQ(p2.agent_render_ms(), 1.5);
  EXPECT_FLOAT_EQ(p2.agent_backbone_ms(), 2.5);
  EXPECT_FLOAT_EQ(p2.agent_pose_publish_ms(), 0.5);
  EXPECT_FLOAT_EQ(p2.agent_queue_ms(), 3.0);
  EXPECT_FLOAT_EQ(p2.agent_serve_ms(), 4.0);
  EXPECT_TRUE(p2.has_decode_ms());
  // The real agent measured its own serving: a time, not a default.
  const config::PartnerOutcome& p1 = partner(1);
  EXPECT_EQ(p1.outcome(), "ok");
  ASSERT_TRUE(p1.has_agent_serve_ms());
  EXPECT_GT(p1.agent_serve_ms(), 0.0);
  EXPECT_EQ(ego_->counters().bad_agent_timing, 0u);
}

TEST_F(EgoProtocol, ImplausibleAgentTimesAreLeftOutAndCounted) {
  auto a1 = make_agent(agent1_bus_, 1);
  InterceptedPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<msg::AgentTiming> bad = {timing(nan, 1, 1, 1, 1), timing(1, -2, 1, 1, 1), timing(1, 1, 1, 1, inf),
                                             timing(1, 1, 2e6f, 1, 1)};
  uint64_t parts = 0;
  for (const msg::AgentTiming& t : bad) {
    a2.rewrite = [t](msg::FeatureResponse& r) { r.timing(t); };
    run_frame();
    const config::PartnerOutcome& p2 = partner(2);
    EXPECT_EQ(p2.outcome(), "ok") << "the features are still good";
    EXPECT_FALSE(p2.has_agent_serve_ms());
    EXPECT_FALSE(p2.has_agent_render_ms());
    parts += p2.cameras_asked();  // one part per camera, each carrying the times
  }
  EXPECT_GE(parts, bad.size());
  EXPECT_EQ(ego_->counters().bad_agent_timing, parts) << "counted per part";
}

TEST_F(EgoProtocol, EgoStagesFollowItsClock) {
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = make_agent(agent2_bus, 2);
  const double frame_ms = run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  const config::Latency& l = ego_->last_record().latency();
  // The hand clock stands still while the ego works; it moves 1 ms per step
  // while the ego waits. Every stage fits in the frame, and the middleware
  // path (selection start to fusion done) in the total.
  for (double ms : {l.own_sensing_ms(), l.pose_wait_ms(), l.selection_ms(), l.decode_ms(), l.fusion_ms(), l.head_ms()}) {
    EXPECT_GE(ms, 0.0);
    EXPECT_LE(ms, frame_ms);
  }
  EXPECT_LE(l.middleware_ms(), l.total_ms());
  EXPECT_DOUBLE_EQ(l.total_ms(), frame_ms);
}

}  // namespace
}  // namespace actformer::ego

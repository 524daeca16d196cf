// The frame paths an ego and an agent report (NodeReady) on the in-process
// bus: every path a frame uses, matched only while the peer's endpoint is
// there; a report goes out at the start and on every change.

#include "tests/ego/ego_protocol_fixture.h"

#include "common/pubsub/frame_path_report.h"

namespace actformer::ego {
namespace {

std::vector<std::string> unmatched(const msg::NodeReady& report) {
  std::vector<std::string> names;
  for (const msg::FramePath& p : report.paths()) {
    if (!p.matched()) names.push_back(p.topic() + (p.outgoing() ? " to " : " from ") + p.peer());
  }
  return names;
}

TEST_F(EgoProtocol, TheEgoReportsEveryPathToEachPartnerAndTheWorld) {
  auto report = pubsub::FramePathReport::create(ego_bus_);
  ASSERT_TRUE(report.is_ok());
  ego_->declare_paths(**report);
  const msg::NodeReady alone = (*report)->current();
  EXPECT_EQ(alone.node(), "ego_0");
  EXPECT_EQ(alone.paths().size(), 7u);  // 3 per partner, FrameDone
  EXPECT_EQ(unmatched(alone).size(), 7u);

  auto a1 = make_agent(agent1_bus_, 1);
  pubsub::InProcessBus world{"world", hub_};
  auto done_reader = world.subscribe(pubsub::topics::kFrameDone, [](const msg::FrameDone&, const pubsub::SampleInfo&) {});
  ASSERT_TRUE(done_reader.is_ok());
  EXPECT_EQ(unmatched((*report)->current()),
            (std::vector<std::string>{"AgentPose from agent_2", "FeatureResponse_ego_0 from agent_2", "QueryRequest_agent_2 to agent_2"}));
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  auto a2 = make_agent(agent2_bus, 2);
  EXPECT_TRUE(unmatched((*report)->current()).empty());
}

TEST_F(EgoProtocol, TheAgentReportsItsPathsToItsEgosOnEveryChangeAndOnRefresh) {
  auto a1 = make_agent(agent1_bus_, 1);
  auto report = pubsub::FramePathReport::create(agent1_bus_);
  ASSERT_TRUE(report.is_ok());
  a1->declare_paths(**report);
  pubsub::InProcessBus world{"world", hub_};
  std::vector<msg::NodeReady> heard;
  auto reader = world.subscribe(pubsub::topics::kNodeReady, [&](const msg::NodeReady& r, const pubsub::SampleInfo&) { heard.push_back(r); });
  ASSERT_TRUE(reader.is_ok());
  EXPECT_TRUE((*report)->publish_if_changed());   // the first report always goes
  EXPECT_FALSE((*report)->publish_if_changed());  // nothing changed
  EXPECT_TRUE((*report)->publish_if_changed(/*always=*/true));  // the periodic refresh
  hub_->drain();
  ASSERT_EQ(heard.size(), 2u);
  heard.erase(heard.begin());
  hub_->drain();
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_TRUE(unmatched(heard[0]).empty());  // the fixture's ego is on the hub
  ego_.reset();                                   // the ego leaves
  EXPECT_TRUE((*report)->publish_if_changed());
  hub_->drain();
  ASSERT_EQ(heard.size(), 2u);
  EXPECT_EQ(unmatched(heard[1]), (std::vector<std::string>{"AgentPose to ego_0", "QueryRequest_agent_1 from ego_0", "FeatureResponse_ego_0 to ego_0"}));
}

TEST_F(EgoProtocol, ASingleModeEgoReportsNoPathToPartnersItNeverAsks) {
  EgoOptions options = base_options();
  options.mode = config::MODE_SINGLE;
  pubsub::InProcessBus single_bus{"ego_0", hub_};
  ego_.reset();
  ego_ = make_ego(single_bus, options);
  auto report = pubsub::FramePathReport::create(single_bus);
  ASSERT_TRUE(report.is_ok());
  ego_->declare_paths(**report);
  const msg::NodeReady paths = (*report)->current();
  ASSERT_EQ(paths.paths().size(), 1u);  // agents do not run in single mode: the world must not wait for them
  EXPECT_EQ(paths.paths()[0].topic(), "FrameDone");
}

}  // namespace
}  // namespace actformer::ego

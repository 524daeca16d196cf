// The in-process backend: delivery order, copies, transient-local poses,
// type checks, and the accounting every backend shares.

#include <gtest/gtest.h>

#include "common/pubsub/inproc/inproc_bus.h"
#include "common/pubsub/link_stats_publisher.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

// The type's serialized size by actually serializing it into a roomy
// buffer (independent of the accounting path, which asks the size; the
// DDS tests check these bytes against the generated DDS type support).
std::size_t serialized_length(const msg::QueryRequest& request) {
  std::vector<uint8_t> buffer(1 << 20);
  const std::size_t length = type_support<msg::QueryRequest>().serialize_to(&request, buffer.data(), buffer.size());
  EXPECT_GT(length, 0u);
  return length;
}

msg::QueryRequest request_to(uint32_t agent, uint64_t frame, std::size_t mask_bytes) {
  msg::QueryRequest request;
  request.ego_id(0);
  request.target_agent_id(agent);
  request.frame_id(frame);
  msg::CameraMask mask;
  mask.camera_id(2);
  mask.data(std::vector<uint8_t>(mask_bytes, 0x0f));
  request.cameras({mask});
  return request;
}

TEST(InProcessBus, DeliversCopiesInOrderOnDrain) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus ego("ego_0", hub), agent("agent_1", hub);
  std::vector<uint64_t> frames;
  std::vector<std::string> sources;
  auto sub = agent.subscribe(topics::kQueryRequest, [&](const msg::QueryRequest& r, const SampleInfo& info) {
    frames.push_back(r.frame_id());
    sources.push_back(info.source);
  });
  ASSERT_TRUE(sub.is_ok());
  auto pub = ego.publisher(topics::kQueryRequest);
  ASSERT_TRUE(pub.is_ok());
  EXPECT_EQ(pub->matched_readers(), 1u);
  EXPECT_EQ(sub->matched_writers(), 1u);

  msg::QueryRequest r = request_to(1, 10, 8);
  ASSERT_TRUE(pub->write(r).is_ok());
  r.frame_id(11);  // the bus copied the first sample
  ASSERT_TRUE(pub->write(r).is_ok());
  EXPECT_TRUE(frames.empty()) << "nothing is delivered before drain()";
  EXPECT_EQ(hub->drain(), 2u);
  EXPECT_EQ(frames, (std::vector<uint64_t>{10, 11}));
  EXPECT_EQ(sources, (std::vector<std::string>{"ego_0", "ego_0"}));
}

TEST(InProcessBus, AccountsSerializedSizeOnBothSides) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus ego("ego_0", hub), agent("agent_3", hub);
  auto sub = agent.subscribe(topics::kQueryRequest, [](const msg::QueryRequest&, const SampleInfo&) {});
  auto pub = ego.publisher(topics::kQueryRequest);
  ASSERT_TRUE(sub.is_ok() && pub.is_ok());
  const msg::QueryRequest r = request_to(3, 77, 1000);
  ASSERT_TRUE(pub->write(r).is_ok());
  hub->drain();
  const std::size_t size = serialized_length(r);
  const auto sent = ego.meter().snapshot(), received = agent.meter().snapshot();
  EXPECT_EQ(sent.sum(accounting::Direction::kSent, "QueryRequest", "agent_3").payload_bytes, size);
  EXPECT_EQ(received.sum(accounting::Direction::kReceived, "QueryRequest", "ego_0").payload_bytes, size);
  EXPECT_EQ(sent.sum_frame(77, accounting::Direction::kSent).samples, 1u);
  EXPECT_EQ(received.sum_frame(77, accounting::Direction::kReceived).payload_bytes, size);
}

TEST(InProcessBus, LateSubscriberGetsLastPosePerAgent) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus a1("agent_1", hub), a2("agent_2", hub), ego("ego_0", hub);
  auto p1 = a1.publisher(topics::kAgentPose);
  auto p2 = a2.publisher(topics::kAgentPose);
  ASSERT_TRUE(p1.is_ok() && p2.is_ok());
  for (uint64_t frame : {1, 2, 3}) {
    msg::AgentPose pose;
    pose.agent_id(1);
    pose.frame_id(frame);
    ASSERT_TRUE(p1->write(pose).is_ok());
    pose.agent_id(2);
    pose.frame_id(frame * 10);
    ASSERT_TRUE(p2->write(pose).is_ok());
  }
  hub->drain();
  std::map<uint32_t, uint64_t> latest;
  auto sub = ego.subscribe(topics::kAgentPose, [&](const msg::AgentPose& p, const SampleInfo&) { latest[p.agent_id()] = p.frame_id(); });
  ASSERT_TRUE(sub.is_ok());
  EXPECT_EQ(hub->drain(), 2u);
  EXPECT_EQ(latest, (std::map<uint32_t, uint64_t>{{1, 3}, {2, 30}}));
}

TEST(InProcessBus, TopicTypeMismatchIsAnError) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus node("n", hub);
  ASSERT_TRUE(node.publisher(Topic<msg::Detections>{"X", TopicQos::kDetections}).is_ok());
  auto wrong = node.publisher(Topic<msg::WorldState>{"X", TopicQos::kWorldState});
  ASSERT_FALSE(wrong.is_ok());
  EXPECT_NE(wrong.status().message().find("carries"), std::string::npos);
}

TEST(InProcessBus, UnsubscribedReaderGetsNothing) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus node("n", hub);
  int calls = 0;
  auto pub = node.publisher(topics::kDetections);
  {
    auto sub = node.subscribe(topics::kDetections, [&](const msg::Detections&, const SampleInfo&) { ++calls; });
    ASSERT_TRUE(pub->write(msg::Detections{}).is_ok());
  }
  EXPECT_EQ(hub->drain(), 0u);
  EXPECT_EQ(calls, 0);
}

TEST(LinkStats, WindowsReportTheTrafficSinceTheLastOne) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus ego("ego_0", hub), agent("agent_5", hub);
  auto sub = agent.subscribe(topics::kQueryRequest, [](const msg::QueryRequest&, const SampleInfo&) {});
  auto pub = ego.publisher(topics::kQueryRequest);
  auto stats = LinkStatsPublisher::create(ego);
  ASSERT_TRUE(sub.is_ok() && pub.is_ok() && stats.is_ok());
  const msg::QueryRequest r = request_to(5, 1, 100);
  ASSERT_TRUE(pub->write(r).is_ok());
  ASSERT_TRUE(pub->write(r).is_ok());
  const msg::LinkStats first = (*stats)->next_window(1'000);
  EXPECT_EQ(first.node(), "ego_0");
  ASSERT_EQ(first.entries().size(), 1u);
  EXPECT_EQ(first.entries()[0].topic(), "QueryRequest");
  EXPECT_EQ(first.entries()[0].peer(), "agent_5");
  EXPECT_TRUE(first.entries()[0].outgoing());
  EXPECT_EQ(first.entries()[0].samples(), 2u);
  EXPECT_EQ(first.entries()[0].payload_bytes(), 2 * serialized_length(r));
  ASSERT_TRUE(pub->write(r).is_ok());
  ASSERT_TRUE((*stats)->publish_window(3'000).is_ok());  // the LinkStats write itself is not reported
  const msg::LinkStats second = (*stats)->next_window(4'000);
  EXPECT_EQ(second.window_ns(), 1'000u);
  EXPECT_TRUE(second.entries().empty()) << "nothing moved since the last window";
}

}  // namespace
}  // namespace actformer::pubsub

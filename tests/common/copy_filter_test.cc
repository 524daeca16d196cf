// CopyFilter (common/pubsub/copy_filter.h) and the Bus writing every sample
// of a two-copy topic twice (copies_of, topic.h) on the in-process bus: node
// code sees each sample once, the meter counts both copies.
#include <gtest/gtest.h>

#include "common/pubsub/copy_filter.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

msg::AgentPose pose(uint32_t agent, uint64_t frame) {
  msg::AgentPose p;
  p.agent_id(agent);
  p.frame_id(frame);
  return p;
}

TEST(CopyFilter, RefusesARepeatOfTheLastSampleFromTheSameSourceOnly) {
  CopyFilter filter(type_support<msg::AgentPose>());
  const msg::AgentPose same = pose(1, 5), next = pose(1, 6), other = pose(2, 5);
  EXPECT_TRUE(filter.admit(&same, "agent_1"));
  EXPECT_FALSE(filter.admit(&same, "agent_1"));   // the copy
  EXPECT_TRUE(filter.admit(&same, "agent_9"));    // the same bytes from another node
  EXPECT_TRUE(filter.admit(&next, "agent_1"));
  EXPECT_FALSE(filter.admit(&next, "agent_1"));
  EXPECT_TRUE(filter.admit(&other, "agent_2"));
  EXPECT_TRUE(filter.admit(&same, "agent_1"));    // not the last one: a copy cannot come this late
}

TEST(CopyFilter, ForgetsEveryoneRatherThanGrowPastItsBound) {
  CopyFilter filter(type_support<msg::AgentPose>(), 4);
  const msg::AgentPose p = pose(1, 1);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(filter.admit(&p, "node_" + std::to_string(i)));
  EXPECT_FALSE(filter.admit(&p, "node_3"));
  EXPECT_TRUE(filter.admit(&p, "node_4"));  // the table was full: cleared
  EXPECT_TRUE(filter.admit(&p, "node_0"));
}

TEST(CopyFilter, TwoCopyTopicsAreWrittenTwiceCountedTwiceAndDeliveredOnce) {
  auto hub = std::make_shared<InProcessHub>();
  InProcessBus agent("agent_1", hub), ego("ego_0", hub);
  std::vector<uint64_t> poses, requests;
  auto pose_sub = ego.subscribe(topics::kAgentPose, [&](const msg::AgentPose& p, const SampleInfo&) { poses.push_back(p.frame_id()); });
  auto request_sub = agent.subscribe(topics::kQueryRequest, [&](const msg::QueryRequest& r, const SampleInfo&) { requests.push_back(r.frame_id()); });
  ASSERT_TRUE(pose_sub.is_ok() && request_sub.is_ok());
  auto pose_writer = agent.publisher(topics::kAgentPose);
  auto request_writer = ego.publisher(topics::kQueryRequest);
  ASSERT_TRUE(pose_writer.is_ok() && request_writer.is_ok());
  for (uint64_t f = 0; f < 3; ++f) ASSERT_TRUE(pose_writer->write(pose(1, f)).is_ok());
  msg::QueryRequest request;
  request.target_agent_id(1);
  request.frame_id(7);
  ASSERT_TRUE(request_writer->write(request).is_ok());
  hub->drain();
  EXPECT_EQ(poses, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(requests, (std::vector<uint64_t>{7}));  // a one-copy topic is written once
  EXPECT_EQ(ego.duplicate_copies(), 3u);
  EXPECT_EQ(agent.duplicate_copies(), 0u);
  EXPECT_EQ(agent.meter().snapshot().sum(accounting::Direction::kSent, "AgentPose").samples, 6u);
  EXPECT_EQ(ego.meter().snapshot().sum(accounting::Direction::kReceived, "AgentPose").samples, 6u);
  EXPECT_EQ(ego.meter().snapshot().sum(accounting::Direction::kSent, "QueryRequest").samples, 1u);
}

}  // namespace
}  // namespace actformer::pubsub

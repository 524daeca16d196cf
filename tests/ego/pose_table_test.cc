// The ego's table of partners' poses on its own: the window around the
// ego's frame, poses held aside until the ego's frame reaches them, a world
// restart clearing it, and its bounds per agent and in agents.

#include <gtest/gtest.h>

#include "ego/pose_table.h"

namespace actformer::ego {
namespace {

msg::AgentPose pose(uint32_t agent, uint64_t frame) {
  msg::AgentPose p;
  p.agent_id(agent);
  p.frame_id(frame);
  return p;
}

TEST(PoseTable, OnlyPosesWithinTheWindowOfTheEgosFrameAreUsable) {
  PoseTable table(/*window=*/2);
  table.advance_to(10);
  EXPECT_EQ(*table.add(pose(1, 12)), PoseTable::Added::kUsable);
  EXPECT_EQ(*table.add(pose(1, 8)), PoseTable::Added::kUsable);
  EXPECT_EQ(*table.add(pose(1, 13)), PoseTable::Added::kHeldAside);
  EXPECT_EQ(*table.add(pose(1, 7)), PoseTable::Added::kHeldAside);
  EXPECT_NE(table.find(1, 12), nullptr);
  EXPECT_EQ(table.find(1, 13), nullptr);
  EXPECT_EQ(table.find(2, 12), nullptr);
  // The ego moves on: 8 falls out of the window, the held-aside 13 comes in.
  EXPECT_FALSE(table.advance_to(11));
  EXPECT_EQ(table.find(1, 8), nullptr);
  EXPECT_NE(table.find(1, 13), nullptr);
  EXPECT_EQ(*table.current(), 11u);
}

TEST(PoseTable, AFrameGoingBackClearsTheTableButKeepsWhatWasHeldAside) {
  PoseTable table(2);
  table.advance_to(50);
  ASSERT_TRUE(table.add(pose(1, 50)).is_ok());
  ASSERT_TRUE(table.add(pose(2, 1)).is_ok());  // a restarted world's frame, seen before the ego's
  EXPECT_TRUE(table.advance_to(0));
  EXPECT_EQ(table.find(1, 50), nullptr);
  EXPECT_NE(table.find(2, 1), nullptr);
}

TEST(PoseTable, HoldsAtMostTwoWindowsPlusOneAPerAgentAndMaxAgents) {
  PoseTable table(/*window=*/3, /*max_agents=*/2);
  for (uint64_t f = 0; f < 20; ++f) ASSERT_TRUE(table.add(pose(1, f)).is_ok());  // before any frame: the newest 7
  int usable = 0;
  for (uint64_t f = 0; f < 20; ++f) usable += table.find(1, f) != nullptr;
  EXPECT_EQ(usable, 7);
  EXPECT_NE(table.find(1, 19), nullptr);
  EXPECT_EQ(table.find(1, 12), nullptr);
  ASSERT_TRUE(table.add(pose(2, 0)).is_ok());
  EXPECT_FALSE(table.add(pose(3, 0)).is_ok());  // a third agent: refused
  EXPECT_TRUE(table.add(pose(2, 1)).is_ok());   // the known ones still go in
}

}  // namespace
}  // namespace actformer::ego

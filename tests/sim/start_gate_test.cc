// The world's start gate on hand-made NodeReady reports: frame 0 waits
// until every reported path is matched at both of its ends, the gate names
// what is missing, and bad reports are refused at the boundary.

#include <gtest/gtest.h>

#include <thread>

#include "sim_harness/world_server/start_gate.h"

namespace actformer::sim {
namespace {

msg::FramePath path(const std::string& topic, const std::string& peer, bool outgoing, bool matched) {
  msg::FramePath p;
  p.topic(topic);
  p.peer(peer);
  p.outgoing(outgoing);
  p.matched(matched);
  return p;
}

msg::NodeReady report_of(const std::string& node, std::vector<msg::FramePath> paths) {
  msg::NodeReady r;
  r.node(node);
  r.paths(std::move(paths));
  return r;
}

const WorldEnds kWorldMatchedAll = {{"WorldState", {"ego_0", "agent_1", "conductor"}}, {"FrameDone", {"ego_0"}}};

TEST(StartGate, OpensOnlyWhenEveryReportedPathIsMatchedAtBothEnds) {
  StartGate gate({"ego_0", "agent_1", "conductor"});
  EXPECT_EQ(gate.gaps(kWorldMatchedAll), (std::vector<std::string>{"ego_0: no NodeReady report yet", "agent_1: no NodeReady report yet"}));
  ASSERT_TRUE(gate.accept(report_of("ego_0", {path("AgentPose", "agent_1", false, false), path("FrameDone", "world", true, true)}), "ego_0").is_ok());
  ASSERT_TRUE(gate.accept(report_of("agent_1", {path("AgentPose", "ego_0", true, true)}), "agent_1").is_ok());
  EXPECT_EQ(gate.gaps(kWorldMatchedAll), (std::vector<std::string>{"AgentPose agent_1 -> ego_0: not matched at ego_0"}));
  ASSERT_TRUE(gate.accept(report_of("ego_0", {path("AgentPose", "agent_1", false, true), path("FrameDone", "world", true, true)}), "ego_0").is_ok());
  EXPECT_TRUE(gate.gaps(kWorldMatchedAll).empty());
  // The world's own ends count too.
  EXPECT_EQ(gate.gaps({{"WorldState", {"ego_0", "agent_1", "conductor"}}, {"FrameDone", {}}}),
            (std::vector<std::string>{"FrameDone ego_0 -> world: not matched at world"}));
  EXPECT_EQ(gate.gaps({{"WorldState", {"ego_0", "agent_1"}}, {"FrameDone", {"ego_0"}}}),
            (std::vector<std::string>{"WorldState world -> conductor: not matched at world"}));
}

TEST(StartGate, RefusesForgedAndOversizedReportsAndIgnoresStrangers) {
  StartGate gate({"ego_0"});
  EXPECT_TRUE(gate.accept(report_of("agent_3", {}), "agent_3").is_ok());  // a node the world does not wait for: ignored
  EXPECT_EQ(gate.refused(), 0u);
  EXPECT_FALSE(gate.accept(report_of("agent_1", {}), "ego_0").is_ok());  // names another node
  EXPECT_FALSE(gate.accept(report_of("ego_0", std::vector<msg::FramePath>(StartGate::kMaxPaths + 1, path("T", "x", true, true))), "ego_0").is_ok());
  EXPECT_FALSE(gate.accept(report_of("ego_0", {path("", "world", true, true)}), "ego_0").is_ok());
  EXPECT_FALSE(gate.accept(report_of("ego_0", {path("T", std::string(StartGate::kMaxName + 1, 'x'), true, true)}), "ego_0").is_ok());
  EXPECT_EQ(gate.refused(), 4u);
  EXPECT_EQ(gate.gaps(kWorldMatchedAll), (std::vector<std::string>{"ego_0: no NodeReady report yet"}));
  ASSERT_TRUE(gate.accept(report_of("ego_0", {path("Unknown", "world", true, true)}), "ego_0").is_ok());
  EXPECT_EQ(gate.gaps(kWorldMatchedAll), (std::vector<std::string>{"Unknown ego_0 -> world: the world has no endpoint on Unknown"}));
}

TEST(StartGate, NamesAPathMissingAtTheWorldOnce) {
  StartGate gate({"agent_1"});
  ASSERT_TRUE(gate.accept(report_of("agent_1", {path("WorldState", "world", false, true)}), "agent_1").is_ok());
  EXPECT_EQ(gate.gaps({{"WorldState", {}}, {"FrameDone", {}}}), (std::vector<std::string>{"WorldState world -> agent_1: not matched at world"}));
}

TEST(StartGate, WaitReturnsOnceOpenOrTheGapsLeftAtTheTimeout) {
  StartGate gate({"ego_0"});
  const auto never = [] { return false; };
  const auto world = [] { return kWorldMatchedAll; };
  EXPECT_EQ(gate.wait(world, std::chrono::milliseconds(50), never), (std::vector<std::string>{"ego_0: no NodeReady report yet"}));
  EXPECT_EQ(gate.wait(world, std::chrono::seconds(60), [] { return true; }).size(), 1u);  // a stop ends the wait
  std::thread reporter([&gate] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    (void)gate.accept(report_of("ego_0", {path("FrameDone", "world", true, true)}), "ego_0");
  });
  EXPECT_TRUE(gate.wait(world, std::chrono::seconds(60), never).empty());
  reporter.join();
}

// Two processes started with one id: two WorldState readers carry the
// name. The gate names it and never opens; the world refuses to run.
TEST(StartGate, NamesANodeThatJoinedTwice) {
  StartGate gate({"ego_1"});
  ASSERT_TRUE(gate.accept(report_of("ego_1", {}), "ego_1").is_ok());
  const WorldEnds twice = {{"WorldState", {"ego_1", "agent_2", "ego_1"}}, {"FrameDone", {"ego_1"}}};
  EXPECT_EQ(gate.duplicates(twice), (std::vector<std::string>{"ego_1"}));
  EXPECT_EQ(gate.gaps(twice), (std::vector<std::string>{"ego_1: more than one node of this name (one id started twice?)"}));
  EXPECT_TRUE(gate.duplicates({{"WorldState", {"ego_1"}}}).empty());
}

}  // namespace
}  // namespace actformer::sim

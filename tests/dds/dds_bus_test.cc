// DdsBus within one process over real Fast DDS: peer names come from
// discovery, AgentPose is transient-local per key, types are checked,
// discovery through a Discovery Server works.

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

TransportConfig config(int domain) {
  TransportConfig c;
  c.domain_id = static_cast<uint32_t>(domain);
  return c;
}

TEST(DdsBus, LateReaderGetsLastPosePerAgentWithPeerNames) {
  auto agent = DdsBus::create("agent_4", config(43));
  ASSERT_TRUE(agent.is_ok()) << agent.status().to_string();
  auto pub = (*agent)->publisher(topics::kAgentPose);
  ASSERT_TRUE(pub.is_ok());
  for (uint64_t frame : {1, 2, 3}) {
    msg::AgentPose pose;
    pose.agent_id(4);
    pose.frame_id(frame);
    ASSERT_TRUE(pub->write(pose).is_ok());
  }

  auto ego = DdsBus::create("ego_0", config(43));
  ASSERT_TRUE(ego.is_ok());
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::pair<uint64_t, std::string>> seen;
  auto sub = (*ego)->subscribe(topics::kAgentPose, [&](const msg::AgentPose& p, const SampleInfo& info) {
    std::lock_guard lock(mutex);
    seen.emplace_back(p.frame_id(), info.source);
    cv.notify_all();
  });
  ASSERT_TRUE(sub.is_ok());
  std::unique_lock lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(20), [&] { return !seen.empty(); }));
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // nothing older should follow
  lock.lock();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].first, 3u);
  EXPECT_EQ(seen[0].second, "agent_4");
  EXPECT_EQ((*ego)->meter().snapshot().sum(accounting::Direction::kReceived, "AgentPose", "agent_4").samples, 1u);
  // Each pose went twice (copies_of); the late reader got the last one, once.
  EXPECT_EQ((*agent)->meter().snapshot().sum(accounting::Direction::kSent, "AgentPose").samples, 3u * copies_of(TopicQos::kAgentPose));
}

// No stale traffic: a response writer with a lifespan drops what expired
// from its history, so a late reader never gets it; one without keeps its
// transient-local history (keep-last 4) for the late reader. A changed
// lifespan applies to what is written after the change.
TEST(DdsBus, ExpiredResponsesAreNotReplayedToALateReader) {
  auto agent = DdsBus::create("agent_1", config(48));
  ASSERT_TRUE(agent.is_ok()) << agent.status().to_string();
  auto lasting = (*agent)->publisher(topics::feature_response_for(0));
  auto expiring = (*agent)->publisher(topics::feature_response_for(0));
  ASSERT_TRUE(lasting.is_ok() && expiring.is_ok());
  ASSERT_TRUE(expiring->set_lifespan(std::chrono::milliseconds(100)).is_ok());
  EXPECT_FALSE(expiring->set_lifespan(std::chrono::milliseconds(-1)).is_ok());
  const auto response = [](uint64_t id) {
    msg::FeatureResponse r;
    r.request_id(id);
    r.agent_id(1);
    return r;
  };
  ASSERT_TRUE(lasting->write(response(1)).is_ok());
  ASSERT_TRUE(expiring->write(response(101)).is_ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // 101 expires
  ASSERT_TRUE(expiring->set_lifespan(std::chrono::milliseconds(0)).is_ok());  // none again, so 102 waits for the late reader
  ASSERT_TRUE(lasting->write(response(2)).is_ok());
  ASSERT_TRUE(expiring->write(response(102)).is_ok());

  auto ego = DdsBus::create("ego_0", config(48));
  ASSERT_TRUE(ego.is_ok());
  std::mutex mutex;
  std::condition_variable cv;
  std::set<uint64_t> seen;
  auto sub = (*ego)->subscribe(topics::feature_response_for(0), [&](const msg::FeatureResponse& r, const SampleInfo&) {
    std::lock_guard lock(mutex);
    seen.insert(r.request_id());
    cv.notify_all();
  });
  ASSERT_TRUE(sub.is_ok());
  std::unique_lock lock(mutex);
  EXPECT_TRUE(cv.wait_for(lock, std::chrono::seconds(20), [&] { return seen.count(1) && seen.count(2) && seen.count(102); }));
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  lock.lock();
  EXPECT_EQ(seen, (std::set<uint64_t>{1, 2, 102})) << "the expired response 101 reached a late reader";
}

// A late reader gets the last pose of every agent of a fleet: each agent has
// its own writer (AgentPose is not keyed; once, with a keyed topic, Fast DDS's
// default of 10 instances per reader lost agents past the tenth).
TEST(DdsBus, LateReaderGetsTheLastPoseOfEveryAgent) {
  auto fleet = DdsBus::create("fleet", config(45));
  ASSERT_TRUE(fleet.is_ok());
  std::vector<Publisher<msg::AgentPose>> writers;
  for (uint32_t agent = 0; agent < 25; ++agent) {
    auto pub = (*fleet)->publisher(topics::kAgentPose);
    ASSERT_TRUE(pub.is_ok());
    for (uint64_t frame = 0; frame < 2; ++frame) {
      msg::AgentPose pose;
      pose.agent_id(agent);
      pose.frame_id(frame);
      ASSERT_TRUE(pub->write(pose).is_ok());
    }
    writers.push_back(std::move(pub).value());
  }
  auto ego = DdsBus::create("ego_0", config(45));
  std::mutex mutex;
  std::set<uint32_t> agents;
  std::size_t samples = 0;
  auto sub = (*ego)->subscribe(topics::kAgentPose, [&](const msg::AgentPose& p, const SampleInfo&) {
    std::lock_guard lock(mutex);
    agents.insert(p.agent_id());
    ++samples;
    EXPECT_EQ(p.frame_id(), 1u) << "a late reader gets each agent's last pose only";
  });
  ASSERT_TRUE(sub.is_ok());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(mutex);
      if (agents.size() == 25) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // nothing more should follow
  std::lock_guard lock(mutex);
  EXPECT_EQ(agents.size(), 25u);
  EXPECT_EQ(samples, 25u);
}

// Two clients of a Fast DDS Discovery Server (fastdds-tools) find each
// other through it: their only discovery locator is the server's. Without
// a server they stay apart.
TEST(DdsBus, DiscoveryServerClientsFindEachOther) {
  const char* server_binary = "/usr/bin/fast-discovery-server";
  if (!std::filesystem::exists(server_binary)) GTEST_SKIP() << server_binary << " is missing (Debian package fastdds-tools)";
  auto client_config = [](const std::string& server) {
    TransportConfig c = config(45);
    c.kind = TransportConfig::Kind::kUdp;
    c.discovery_server = server;
    return c;
  };
  auto deliveries = [&](const std::string& server, int wait_ms) {
    auto ego = DdsBus::create("ego_0", client_config(server));
    auto agent = DdsBus::create("agent_1", client_config(server));
    if (!ego.is_ok() || !agent.is_ok()) return -1;
    std::atomic<int> seen{0};
    auto sub = (*ego)->subscribe(topics::kAgentPose, [&](const msg::AgentPose&, const SampleInfo&) { ++seen; });
    auto pub = (*agent)->publisher(topics::kAgentPose);
    if (!sub.is_ok() || !pub.is_ok()) return -1;
    msg::AgentPose pose;
    pose.agent_id(1);
    (void)pub->write(pose);
    for (int i = 0; i < wait_ms / 100 && seen == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return seen.load();
  };
  auto server = process::ChildProcess::spawn({server_binary, "-i", "0", "-l", "127.0.0.1", "-p", "11845"},
                                             ::testing::TempDir() + "/discovery_server.log");
  ASSERT_TRUE(server.is_ok());
  EXPECT_EQ(deliveries("127.0.0.1:11845", 10000), 1);
  server->signal(SIGINT);
  (void)server->wait_for(std::chrono::seconds(5));
  EXPECT_EQ(deliveries("127.0.0.1:11846", 3000), 0) << "no server there: nothing to discover through";
}

TEST(DdsBus, RejectsBadConfigAndTypeMismatch) {
  TransportConfig bad = config(500);
  EXPECT_EQ(DdsBus::create("x", bad).status().code(), ErrorCode::kInvalidArgument);
  bad = config(1);
  bad.initial_peers = {"not-an-ip"};
  EXPECT_NE(DdsBus::create("x", bad).status().message().find("IPv4"), std::string::npos);

  for (const char* server : {"127.0.0.1", "127.0.0.1:0", "127.0.0.1:70000", "host:11811"}) {
    bad = config(1);
    bad.kind = TransportConfig::Kind::kUdp;
    bad.discovery_server = server;
    EXPECT_NE(DdsBus::create("x", bad).status().message().find("discovery server"), std::string::npos) << server;
  }
  bad = config(1);
  bad.discovery_server = "127.0.0.1:11811";
  EXPECT_NE(DdsBus::create("x", bad).status().message().find("needs the UDP transport"), std::string::npos);

  auto bus = DdsBus::create("node", config(44));
  ASSERT_TRUE(bus.is_ok());
  ASSERT_TRUE((*bus)->publisher(Topic<msg::Detections>{"Shared", TopicQos::kDetections}).is_ok());
  auto wrong = (*bus)->publisher(Topic<msg::WorldState>{"Shared", TopicQos::kWorldState});
  EXPECT_FALSE(wrong.is_ok());
}

}  // namespace
}  // namespace actformer::pubsub

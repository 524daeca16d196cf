// DDS-Security over real Fast DDS, participants in one process, files from
// scripts/make-certs: authenticated participants with the right
// permissions talk; a participant without a certificate, or with one from
// another CA, reads nothing and injects nothing; a valid identity is
// refused the topics its permissions do not grant; an expired identity
// does not start; a peer is known by its certificate's name, not the one
// it declares.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "tests/support/make_certs.h"

namespace actformer::pubsub {
namespace {

class DdsSecurity : public ::testing::Test {
 protected:
  // The folders are this process's own: ctest runs each case as a process, two at a time.
  static void SetUpTestSuite() {
    made_ = make("certs", "--agents 2") && make("other_ca", "--agents 2") && make("expired", "--agents 1 --expired agent_1");
    if (!made_) return;
    // agent_1's identity, copied under agent_2's file names: a thief's folder.
    std::filesystem::create_directories(folder("stolen"));
    for (const auto& [from, to] : {std::pair{"ca.pem", "ca.pem"}, {"governance.p7s", "governance.p7s"}, {"agent_1.pem", "agent_2.pem"},
                                   {"agent_1.key", "agent_2.key"}, {"agent_1.permissions.p7s", "agent_2.permissions.p7s"}}) {
      std::filesystem::copy_file(folder("certs") + "/" + from, folder("stolen") + "/" + to);
    }
  }
  void SetUp() override { ASSERT_TRUE(made_) << "scripts/make-certs failed; see " << folder("certs") << ".log"; }

  static std::string folder(const std::string& name) {
    return ::testing::TempDir() + "/security_" + std::to_string(::getpid()) + "_" + name;
  }
  static bool make(const std::string& name, const std::string& options) { return testing::make_certs(folder(name), options); }
  static std::string certs() { return folder("certs"); }

  static TransportConfig config(const std::string& security_dir) {
    TransportConfig c;
    c.domain_id = 46;
    c.kind = TransportConfig::Kind::kUdp;  // secure runs over shared memory did not always match (see the README)
    c.security_dir = security_dir;
    return c;
  }
  static inline bool made_ = false;
};

// Counts what `reader` hears of `topic` while `writer` writes a sample every 50 ms for `wait`.
template <class T>
int heard(DdsBus& writer, DdsBus& reader, const Topic<T>& topic, std::chrono::milliseconds wait) {
  std::atomic<int> seen{0};
  auto sub = reader.subscribe(topic, [&](const T&, const SampleInfo&) { ++seen; });
  auto pub = writer.publisher(topic);
  if (!sub.is_ok() || !pub.is_ok()) return -1;
  for (auto end = std::chrono::steady_clock::now() + wait; std::chrono::steady_clock::now() < end && seen == 0;) {
    (void)pub->write(T{});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return seen.load();
}

TEST_F(DdsSecurity, AuthenticatedParticipantsTalkOnTheirTopics) {
  auto world = DdsBus::create("world", config(certs()));
  auto ego = DdsBus::create("ego_0", config(certs()));
  ASSERT_TRUE(world.is_ok()) << world.status().message();
  ASSERT_TRUE(ego.is_ok()) << ego.status().message();
  EXPECT_GT(heard(**world, **ego, topics::kWorldState, std::chrono::seconds(15)), 0);
}

TEST_F(DdsSecurity, WithoutACertificateNothingIsReadOrInjected) {
  auto world = DdsBus::create("world", config(certs()));
  auto ego = DdsBus::create("ego_0", config(certs()));
  auto outsider = DdsBus::create("agent_1", config(""));
  ASSERT_TRUE(world.is_ok() && ego.is_ok() && outsider.is_ok());
  EXPECT_GT(heard(**world, **ego, topics::kWorldState, std::chrono::seconds(15)), 0) << "the members talk meanwhile";
  EXPECT_EQ(heard(**world, **outsider, topics::kWorldState, std::chrono::seconds(3)), 0) << "read a secure writer";
  EXPECT_EQ(heard(**outsider, **ego, topics::kAgentPose, std::chrono::seconds(3)), 0) << "injected into a secure reader";
}

TEST_F(DdsSecurity, ACertificateOfAnotherCaIsRefused) {
  auto world = DdsBus::create("world", config(certs()));
  auto ego = DdsBus::create("ego_0", config(certs()));
  auto stranger = DdsBus::create("ego_0", config(folder("other_ca")));
  ASSERT_TRUE(world.is_ok() && ego.is_ok() && stranger.is_ok());
  EXPECT_GT(heard(**world, **ego, topics::kWorldState, std::chrono::seconds(15)), 0) << "the members talk meanwhile";
  EXPECT_EQ(heard(**world, **stranger, topics::kWorldState, std::chrono::seconds(3)), 0);
}

TEST_F(DdsSecurity, PermissionsGrantEachRoleOnlyItsTopics) {
  auto agent = DdsBus::create("agent_1", config(certs()));
  ASSERT_TRUE(agent.is_ok());
  EXPECT_FALSE(agent->get()->publisher(topics::kWorldState).is_ok()) << "only the world writes WorldState";
  EXPECT_FALSE(agent->get()->subscribe(topics::query_request_for(2), [](const msg::QueryRequest&, const SampleInfo&) {}).is_ok())
      << "agent 1 read agent 2's requests";
  EXPECT_TRUE(agent->get()->subscribe(topics::query_request_for(1), [](const msg::QueryRequest&, const SampleInfo&) {}).is_ok());
  EXPECT_TRUE(agent->get()->publisher(topics::kAgentPose).is_ok());
}

TEST_F(DdsSecurity, AnExpiredCertificateIsRefused) {
  auto world = DdsBus::create("world", config(folder("expired")));
  auto ego = DdsBus::create("ego_0", config(folder("expired")));
  ASSERT_TRUE(world.is_ok() && ego.is_ok());
  auto expired = DdsBus::create("agent_1", config(folder("expired")));
  ASSERT_FALSE(expired.is_ok()) << "a participant started with an expired identity";
  EXPECT_NE(expired.status().message().find("expired"), std::string::npos) << expired.status().message();
  EXPECT_GT(heard(**world, **ego, topics::kWorldState, std::chrono::seconds(15)), 0) << "the members talk meanwhile";
}

// What `reader` hears of AgentPose from `writer`, by the writer's node name as the reader's bus reports it.
std::string pose_source(DdsBus& writer, DdsBus& reader, std::chrono::milliseconds wait) {
  std::mutex mutex;
  std::string source;
  auto sub = reader.subscribe(topics::kAgentPose, [&](const msg::AgentPose&, const SampleInfo& info) {
    std::lock_guard lock(mutex);
    source = info.source;
  });
  auto pub = writer.publisher(topics::kAgentPose);
  if (!sub.is_ok() || !pub.is_ok()) return "cannot open";
  for (auto end = std::chrono::steady_clock::now() + wait; std::chrono::steady_clock::now() < end;) {
    (void)pub->write(msg::AgentPose{});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::lock_guard lock(mutex);
    if (!source.empty()) break;
  }
  std::lock_guard lock(mutex);
  return source;
}

TEST_F(DdsSecurity, APeerIsKnownByTheNameItsCertificateCarries) {
  auto ego = DdsBus::create("ego_0", config(certs()));
  auto agent = DdsBus::create("agent_1", config(certs()));
  auto thief = DdsBus::create("agent_2", config(folder("stolen")));  // agent_1's identity, calling itself agent_2
  ASSERT_TRUE(ego.is_ok() && agent.is_ok() && thief.is_ok());
  EXPECT_EQ(pose_source(**agent, **ego, std::chrono::seconds(15)), "agent_1");
  EXPECT_EQ(pose_source(**thief, **ego, std::chrono::seconds(15)), "unverified(agent_2)");
}

TEST_F(DdsSecurity, AMissingIdentityIsNamed) {
  auto nobody = DdsBus::create("agent_9", config(certs()));
  ASSERT_FALSE(nobody.is_ok());
  EXPECT_NE(nobody.status().message().find("agent_9.pem"), std::string::npos) << nobody.status().message();
}

}  // namespace
}  // namespace actformer::pubsub

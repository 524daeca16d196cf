// DDS-Security over real Fast DDS, participants in one process, files from
// scripts/make-certs: authenticated participants with the right
// permissions talk; a participant without a certificate, or with one from
// another CA, reads nothing and injects nothing; a valid identity is
// refused the topics its permissions do not grant.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const std::string& name : {std::string("certs"), std::string("other_ca")}) {
      const std::string dir = ::testing::TempDir() + "/security_" + name;
      std::filesystem::remove_all(dir);
      const std::string command = std::string(ACTFORMER_SOURCE_DIR) + "/scripts/make-certs " + dir + " --agents 2 > " + dir + ".log 2>&1";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static std::string certs() { return ::testing::TempDir() + "/security_certs"; }
  static std::string other_ca() { return ::testing::TempDir() + "/security_other_ca"; }

  static TransportConfig config(const std::string& security_dir) {
    TransportConfig c;
    c.domain_id = 46;
    c.kind = TransportConfig::Kind::kUdp;  // secure runs over shared memory did not always match (see the README)
    c.security_dir = security_dir;
    return c;
  }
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
  auto stranger = DdsBus::create("ego_0", config(other_ca()));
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

TEST_F(DdsSecurity, AMissingIdentityIsNamed) {
  auto nobody = DdsBus::create("agent_9", config(certs()));
  ASSERT_FALSE(nobody.is_ok());
  EXPECT_NE(nobody.status().message().find("agent_9.pem"), std::string::npos) << nobody.status().message();
}

}  // namespace
}  // namespace actformer::pubsub

// The world server process over real Fast DDS: lockstep frames arrive in
// order and only after FrameDone; SIGTERM stops it cleanly.

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>

#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/messages.h"

namespace actformer {
namespace {

pubsub::TransportConfig transport(int domain) {
  pubsub::TransportConfig c;
  c.domain_id = static_cast<uint32_t>(domain);
  return c;
}

// ... of its own run: a FrameDone echoing another run id (an earlier world's,
// replayed to a restarted one) does not advance it.
TEST(WorldServer, LockstepAdvancesOnlyOnFrameDone) {
  const int domain = 51;
  auto bus = pubsub::DdsBus::create("ego_0", transport(domain));
  ASSERT_TRUE(bus.is_ok());
  auto done = (*bus)->publisher(pubsub::topics::kFrameDone);
  ASSERT_TRUE(done.is_ok());
  std::mutex mutex;
  std::vector<uint64_t> frames;
  std::vector<bool> last;
  uint64_t run_id = 0;
  auto sub = (*bus)->subscribe(pubsub::topics::kWorldState, [&](const msg::WorldState& s, const pubsub::SampleInfo& info) {
    std::lock_guard lock(mutex);
    frames.push_back(s.frame_id());
    run_id = s.run_id();
    last.push_back(s.last_frame());
    EXPECT_EQ(info.source, "world");
    EXPECT_GT(s.actors().size(), 5u);
  });
  ASSERT_TRUE(sub.is_ok());
  // What an ego reports before the world starts (NodeReady).
  auto paths = pubsub::FramePathReport::create(**bus);
  ASSERT_TRUE(paths.is_ok());
  (*paths)->reads(pubsub::topics::kWorldState.name, pubsub::kWorldNodeName, pubsub::writers_of(*sub));
  (*paths)->writes(pubsub::topics::kFrameDone.name, pubsub::kWorldNodeName, pubsub::readers_of(*done));
  (*paths)->start();
  const std::string log = ::testing::TempDir() + "/world_lockstep.log";
  auto world = process::ChildProcess::spawn({ACTFORMER_WORLD, "--scenario", "intersection", "--frames", "4", "--lockstep",
                                             "--domain", std::to_string(domain), "--lockstep-timeout", "20"},
                                            log);
  ASSERT_TRUE(world.is_ok());
  auto frames_seen = [&] {
    std::lock_guard lock(mutex);
    return frames.size();
  };
  for (uint64_t f = 0; f < 4; ++f) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (frames_seen() < f + 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(frames_seen(), f + 1) << "frame " << f << " (log: " << log << ")";
    msg::FrameDone d;
    d.frame_id(f);
    {
      std::lock_guard lock(mutex);
      d.run_id(run_id + 1);  // another run's
    }
    ASSERT_TRUE(done->write(d).is_ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_EQ(frames_seen(), f + 1) << "the world advanced without a FrameDone of its run";
    d.run_id(d.run_id() - 1);
    ASSERT_TRUE(done->write(d).is_ok());
  }
  EXPECT_EQ(world->wait_for(std::chrono::seconds(10)), 0);
  std::lock_guard lock(mutex);
  EXPECT_EQ(frames, (std::vector<uint64_t>{0, 1, 2, 3}));
  EXPECT_EQ(last, (std::vector<bool>{false, false, false, true}));
}

TEST(WorldServer, SigtermStopsItCleanly) {
  const int domain = 52;
  auto world = process::ChildProcess::spawn(
      {ACTFORMER_WORLD, "--frames", "100000", "--rate", "20", "--domain", std::to_string(domain)},
      ::testing::TempDir() + "/world_sigterm.log");
  ASSERT_TRUE(world.is_ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  world->signal(SIGTERM);
  EXPECT_EQ(world->wait_for(std::chrono::seconds(5)), 0);
}

TEST(WorldServer, BadScenarioExitsWithTheReason) {
  auto world = process::ChildProcess::spawn({ACTFORMER_WORLD, "--scenario", "/nonexistent.pbtxt"},
                                            ::testing::TempDir() + "/world_bad.log");
  ASSERT_TRUE(world.is_ok());
  EXPECT_EQ(world->wait_for(std::chrono::seconds(10)), 2);
}


TEST(WorldServer, AForeignReaderDoesNotOpenTheStartGate) {
  // Once: the gate counted matched readers, so any reader (a monitor,
  // another vendor) started the world before the ego existed.
  const int domain = 54;
  auto monitor = pubsub::DdsBus::create("monitor", transport(domain));
  ASSERT_TRUE(monitor.is_ok());
  std::atomic<int> seen_by_monitor{0};
  auto monitor_sub = (*monitor)->subscribe(pubsub::topics::kWorldState,
                                           [&](const msg::WorldState&, const pubsub::SampleInfo&) { ++seen_by_monitor; });
  ASSERT_TRUE(monitor_sub.is_ok());
  auto world = process::ChildProcess::spawn({ACTFORMER_WORLD, "--frames", "5", "--rate", "20", "--domain", std::to_string(domain),
                                             "--wait-for", "ego_0", "--start-timeout", "30"},
                                            ::testing::TempDir() + "/world_gate.log");
  ASSERT_TRUE(world.is_ok());
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_EQ(seen_by_monitor.load(), 0) << "the world started for a reader it does not expect";
  auto ego = pubsub::DdsBus::create("ego_0", transport(domain));
  ASSERT_TRUE(ego.is_ok());
  std::atomic<int> seen_by_ego{0};
  auto ego_sub = (*ego)->subscribe(pubsub::topics::kWorldState, [&](const msg::WorldState&, const pubsub::SampleInfo&) { ++seen_by_ego; });
  ASSERT_TRUE(ego_sub.is_ok());
  auto paths = pubsub::FramePathReport::create(**ego);
  ASSERT_TRUE(paths.is_ok());
  (*paths)->reads(pubsub::topics::kWorldState.name, pubsub::kWorldNodeName, pubsub::writers_of(*ego_sub));
  (*paths)->start();
  EXPECT_EQ(world->wait_for(std::chrono::seconds(20)), 0);
  EXPECT_EQ(seen_by_ego.load(), 5) << "the expected node must see every frame from frame 0";
}

}  // namespace
}  // namespace actformer

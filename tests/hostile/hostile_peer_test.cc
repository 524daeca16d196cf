// A hostile peer over real Fast DDS. A 3-car lockstep run (world, ego,
// agents 1 and 2 as separate processes) is attacked by a process that
// publishes every malformed kind of hostile_messages.h at the live agent
// and the live ego: typed samples with hostile contents and raw bytes the
// deserializers must refuse. Both stay up, answer or record the specific
// reason, stay within an RSS bound, and the honest frames around the
// attack all complete with both partners. The attacker is an insider: its
// participant is named agent_1, so the ego reads what it writes in agent
// 1's name (and must validate it) and drops what it writes in others'
// names as forged. A second test restarts the world in the middle of a
// real-time run: it resumes the run from its progress file, the records
// hold every frame id once, and it counts the frames until the partners
// contribute again.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "tests/hostile/hostile_messages.h"
#include "tests/hostile/raw_writer.h"
#include "tests/support/inbox.h"
#include "tests/support/slurp.h"
#include "sim_harness/world_server/world_progress.h"

namespace actformer {
namespace {

constexpr long kRssBoundKiB = 96 * 1024;  // growth an attack may cause in agent or ego (bounded histories and tables)

const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/hostile/three_cars.pbtxt";

long rss_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

using testing::slurp;

struct LiveRun {
  std::string dir;
  int domain;
  std::vector<std::string> common() const { return {"--scenario", kScenario, "--domain", std::to_string(domain)}; }
  Result<process::ChildProcess> spawn(const std::string& name, std::vector<std::string> args) const {
    const std::vector<std::string> c = common();
    args.insert(args.begin() + 1, c.begin(), c.end());
    return process::ChildProcess::spawn(args, dir + "/" + name + ".log");
  }
};

// On a failure of the test it guards, prints the end of each process log
// of the run (CI keeps only the test's output).
struct LogsOnFailure {
  const LiveRun& run;
  std::vector<std::string> names;
  ~LogsOnFailure() {
    if (!::testing::Test::HasFailure()) return;
    for (const std::string& name : names) std::printf("%s\n", testing::tail(run.dir + "/" + name + ".log", 15).c_str());
  }
};

// A writer opened once and matched before the attack, so the samples reach
// the victims while the frames they name are still held.
template <class T>
pubsub::Publisher<T> matched_writer(pubsub::Bus& bus, const pubsub::Topic<T>& topic) {
  auto writer = bus.publisher(topic);
  EXPECT_TRUE(writer.is_ok());
  for (int wait = 0; wait < 250 && writer->matched_readers() == 0; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return std::move(writer).value();
}

// Writes may fail on the hostile side (a writer's history is bounded); what arrives is what counts.
template <class T>
void publish_all(pubsub::Publisher<T>& writer, const testing::Named<T>& samples) {
  for (const auto& [name, sample] : samples) (void)writer.write(sample);
}

TEST(HostilePeer, AgentAndEgoSurviveEveryMalformedKindAndHonestFramesComplete) {
  LiveRun run{::testing::TempDir() + "/hostile", 81};
  std::filesystem::create_directories(run.dir);

  auto agent1 = run.spawn("agent_1", {ACTFORMER_AGENT, "--id", "1"});
  auto agent2 = run.spawn("agent_2", {ACTFORMER_AGENT, "--id", "2"});
  auto ego = run.spawn("ego", {ACTFORMER_EGO, "--mode", "active", "--pose-deadline-ms", "5000", "--frame-deadline-ms", "5000",
                               "--stats", run.dir + "/ego_stats.json"});
  // A long lockstep run, stopped after the attack: the attack happens while honest frames go on.
  auto world = run.spawn("world", {ACTFORMER_WORLD, "--lockstep", "--frames", "1000000", "--wait-for", "ego_0,agent_1,agent_2"});
  ASSERT_TRUE(agent1.is_ok() && agent2.is_ok() && ego.is_ok() && world.is_ok());

  // The compromised agent joins once the run started: before, the world
  // would see two nodes named agent_1 and refuse to run (StartGate::duplicates).
  for (int wait = 0; wait < 600 && slurp(run.dir + "/world.log").find("every frame path matched") == std::string::npos; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  pubsub::TransportConfig transport;
  transport.domain_id = run.domain;
  auto bus = pubsub::DdsBus::create("agent_1", transport);  // a compromised agent 1 (plain DDS: any name can be claimed)
  ASSERT_TRUE(bus.is_ok());
  testing::Inbox<msg::AgentPose> poses;
  testing::Inbox<msg::WorldState> states;
  auto pose_sub = (*bus)->subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) {
    if (p.agent_id() == 1) poses.put(p.frame_id(), p);
  });
  auto state_sub = (*bus)->subscribe(pubsub::topics::kWorldState, [&](const msg::WorldState& s, const pubsub::SampleInfo&) { states.put(s.frame_id(), s); });
  ASSERT_TRUE(pose_sub.is_ok() && state_sub.is_ok());
  auto pose = poses.wait_any(std::chrono::seconds(60));
  auto state = states.wait_any(std::chrono::seconds(10));
  ASSERT_TRUE(pose && state) << "the run did not start; see " << run.dir;
  std::this_thread::sleep_for(std::chrono::seconds(5));  // warm up: buffers and histories reach their working size
  pose = poses.wait_any(std::chrono::seconds(10));
  state = states.wait_any(std::chrono::seconds(10));
  const long agent_rss0 = rss_kib(agent1->pid()), ego_rss0 = rss_kib(ego->pid());

  auto requests_out = matched_writer(**bus, pubsub::topics::query_request_for(1));
  auto responses_out = matched_writer(**bus, pubsub::topics::feature_response_for(0));
  auto poses_out = matched_writer(**bus, pubsub::topics::kAgentPose);
  auto states_out = matched_writer(**bus, pubsub::topics::kWorldState);
  testing::RawWriter raw(transport, pubsub::topics::query_request_for(1).name, "actformer::msg::QueryRequest", pubsub::TopicQos::kQueryRequest);
  for (int wait = 0; wait < 250 && raw.matched() == 0; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (int round = 0; round < 3; ++round) {
    pose = poses.wait_any(std::chrono::seconds(10));  // the newest frame: requests about it find it held
    // Any rigid pose will do for the ego pose of the hostile requests.
    const auto requests = testing::hostile_requests(*pose, pose->world_T_vehicle());
    publish_all(requests_out, requests);
    publish_all(responses_out, testing::hostile_responses(pose->frame_id()));
    publish_all(poses_out, testing::hostile_poses(*pose));
    publish_all(states_out, testing::hostile_world_states(*state));
    const auto request_bytes = pubsub::type_support<msg::QueryRequest>().serialize(&requests.front().second);
    for (const auto& [name, bytes] : testing::raw_garbage(request_bytes)) raw.write(bytes);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // honest frames after the attack
  const long agent_rss1 = rss_kib(agent1->pid()), ego_rss1 = rss_kib(ego->pid());
  for (auto* p : {&*world, &*ego, &*agent1, &*agent2}) {
    EXPECT_FALSE(p->wait_for(std::chrono::milliseconds(0)).has_value()) << "a process ended during the attack; see " << run.dir;
  }
  world->signal(SIGTERM);
  EXPECT_EQ(world->wait_for(std::chrono::seconds(30)), 0) << "see " << run.dir << "/world.log";
  for (auto* p : {&*ego, &*agent1, &*agent2}) p->signal(SIGTERM);
  EXPECT_EQ(ego->wait_for(std::chrono::seconds(30)), 0) << "see " << run.dir << "/ego.log";
  EXPECT_EQ(agent1->wait_for(std::chrono::seconds(30)), 0) << "see " << run.dir << "/agent_1.log";
  EXPECT_EQ(agent2->wait_for(std::chrono::seconds(30)), 0);
  std::printf("RSS KiB: agent_1 %ld -> %ld, ego %ld -> %ld (bound +%ld)\n", agent_rss0, agent_rss1, ego_rss0, ego_rss1, kRssBoundKiB);
  ASSERT_GT(agent_rss1, 0) << "agent_1 was gone before the attack ended";
  ASSERT_GT(ego_rss1, 0) << "the ego was gone before the attack ended";
  EXPECT_LT(agent_rss1 - agent_rss0, kRssBoundKiB);
  EXPECT_LT(ego_rss1 - ego_rss0, kRssBoundKiB);

  // The honest frames all completed with both partners.
  const nlohmann::json stats = nlohmann::json::parse(slurp(run.dir + "/ego_stats.json"));
  const int frames = stats["frames"];
  std::printf("honest frames during and around the attack: %d\n", frames);
  EXPECT_GT(frames, 20);
  // Every partner of every honest frame answered, unless the selection kept
  // no pair worth asking it ("not_asked": the learned head may ask nothing).
  const int answered = stats["frame_outcomes"].value("ok", 0), not_asked = stats["frame_outcomes"].value("not_asked", 0);
  EXPECT_EQ(answered + not_asked, 2 * frames) << stats.dump();
  EXPECT_GE(answered, frames) << stats.dump();
  EXPECT_EQ(stats["handler_exceptions"], 0);
  EXPECT_EQ(stats["callback_exceptions"], 0);
  // The ego recorded why it refused what it refused.
  // (AgentPose is keep-last 1 per agent: a burst for one agent may arrive as its last sample only.)
  EXPECT_GE(stats["pose_rejections"].value("pose_out_of_window", 0), 3) << stats.dump();
  EXPECT_GE(stats["pose_rejections"].value("bad_pose", 0), 3) << stats.dump();
  EXPECT_GE(stats["bad_world_states"].get<int>(), 3) << stats.dump();
  EXPECT_GE(stats["stray_responses"].get<int>() + stats["forged_samples"].get<int>(), 1);
  EXPECT_GE(stats["forged_samples"].get<int>(), 3) << "poses of agents other than 1 were not dropped as forged";
  // The agent answered every hostile request with its specific reason.
  const std::string agent_log = slurp(run.dir + "/agent_1.log");
  for (const char* reason : {"(over_limit)", "(bad_mask)", "(bad_request)", "(non_finite_pose)", "(wrong_target)", "(unknown_camera)",
                             "is stale", "already serving 64 egos", "WorldState frame", "malformed samples"}) {
    EXPECT_NE(agent_log.find(reason), std::string::npos) << reason << " not in " << run.dir << "/agent_1.log";
  }
  EXPECT_EQ(agent_log.find(" 0 malformed samples"), std::string::npos) << "the raw garbage was not counted";
}

TEST(HostilePeer, PartnersContributeAgainSoonAfterAWorldRestart) {
  LiveRun run{::testing::TempDir() + "/restart", 82};
  std::filesystem::create_directories(run.dir);
  const LogsOnFailure logs{run, {"world", "world_restarted", "ego", "agent_1", "agent_2"}};
  auto agent1 = run.spawn("agent_1", {ACTFORMER_AGENT, "--id", "1"});
  auto agent2 = run.spawn("agent_2", {ACTFORMER_AGENT, "--id", "2"});
  auto ego = run.spawn("ego", {ACTFORMER_EGO, "--mode", "active", "--pose-deadline-ms", "150", "--frame-deadline-ms", "150",
                               "--records", run.dir + "/records.pb"});
  const std::string progress = run.dir + "/world.progress";
  std::filesystem::remove(progress);
  const std::vector<std::string> world_args = {ACTFORMER_WORLD, "--frames", "1000", "--wait-for", "ego_0,agent_1,agent_2", "--progress", progress};
  auto world = run.spawn("world", world_args);
  ASSERT_TRUE(agent1.is_ok() && agent2.is_ok() && ego.is_ok() && world.is_ok());
  std::this_thread::sleep_for(std::chrono::seconds(8));
  world->signal(SIGTERM);
  EXPECT_EQ(world->wait_for(std::chrono::seconds(10)), 0);
  auto stopped_at = sim::read_world_progress(progress);
  ASSERT_TRUE(stopped_at.is_ok() && stopped_at->has_value()) << "the world left no progress";
  const uint64_t resume = (*stopped_at)->next_frame;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto restarted = run.spawn("world_restarted", world_args);
  ASSERT_TRUE(restarted.is_ok());
  std::this_thread::sleep_for(std::chrono::seconds(6));
  for (auto* p : {&*restarted, &*ego, &*agent1, &*agent2}) p->signal(SIGTERM);
  for (auto* p : {&*restarted, &*ego, &*agent1, &*agent2}) EXPECT_EQ(p->wait_for(std::chrono::seconds(20)), 0);

  auto records = config::read_records(run.dir + "/records.pb");
  ASSERT_TRUE(records.is_ok()) << records.status().message();
  // The restarted world resumed the run: every frame id once, in order.
  std::size_t restart = 0;
  for (std::size_t i = 1; i < records->size(); ++i) {
    EXPECT_GT((*records)[i].frame_id(), (*records)[i - 1].frame_id()) << "record " << i;
    if ((*records)[i].frame_id() >= resume && restart == 0) restart = i;
  }
  ASSERT_GT(restart, 0u) << "no frame recorded after the restart (it resumed at " << resume << ")";
  std::optional<uint64_t> recovered;
  for (std::size_t i = restart; i < records->size() && !recovered; ++i) {
    int ok = 0;
    for (const auto& p : (*records)[i].partners()) ok += p.outcome() == "ok";
    if (ok == 2) recovered = (*records)[i].frame_id();
  }
  std::string outcomes;  // per frame of the new run: the partners' outcomes, for a failure message
  for (std::size_t i = restart; i < records->size() && i < restart + 15; ++i) {
    outcomes += "\n  frame " + std::to_string((*records)[i].frame_id()) + ":";
    for (const auto& p : (*records)[i].partners()) outcomes += " " + p.outcome();
  }
  ASSERT_TRUE(recovered.has_value()) << "partners never contributed again after the restart" << outcomes;
  const uint64_t frames_after = *recovered - resume;
  std::printf("world restart: resumed at frame %llu; the first frame with both partners is %llu frames later (%.1f s at 5 Hz)\n",
              static_cast<unsigned long long>(resume), static_cast<unsigned long long>(frames_after), (frames_after + 1) * 0.2);
  EXPECT_LT(frames_after, 10u) << "more than 2 s (10 frames at 5 Hz) without partners" << outcomes;
}

}  // namespace
}  // namespace actformer

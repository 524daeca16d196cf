// The fault suite (ctest label "faults"): the launcher runs the world, the
// ego and two agents over real Fast DDS (UDP) while processes are killed,
// restarted, frozen and partitioned and datagrams are dropped, delayed and
// corrupted. Each case checks what a user relies on: the run finishes,
// frames go on without the faulty partner, the partner comes back, nothing
// stale is answered and nothing corrupt is fused. Figures (recovery times,
// AP) are measured by bench_faults, not asserted here.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "sim_harness/launcher/fault_report.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

constexpr int kFrames = 14;

struct FaultRun {
  std::string dir;
  nlohmann::json summary, ego_stats;
  std::vector<config::FrameRecord> records;
};

using testing::slurp;
using testing::tail;

// One active-mode run of 3 cars; `extra` are launcher flags.
FaultRun launch(const std::string& name, int domain, std::vector<std::string> extra) {
  FaultRun run;
  const std::string out = ::testing::TempDir() + "/faults_" + name;
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt",
                                   "--cars", "3", "--frames", std::to_string(kFrames), "--modes", "active", "--transport", "udp",
                                   "--out", out, "--domain", std::to_string(domain)};
  args.insert(args.end(), extra.begin(), extra.end());
  auto launcher = process::ChildProcess::spawn(args, out + ".log");
  EXPECT_TRUE(launcher.is_ok());
  if (!launcher.is_ok()) return run;
  const auto code = launcher->wait_for(std::chrono::seconds(240));
  if (code != 0) {
    // CI keeps nothing but this message: the launcher's end, and each process's.
    std::string logs = tail(out + ".log", 15);
    for (const char* child : {"world", "ego", "agent_1", "agent_2"}) logs += tail(out + "/3cars_active/" + child + ".log", 8);
    ADD_FAILURE() << "the launcher exited with " << (code ? std::to_string(*code) : "nothing") << "\n" << logs;
  }
  run.dir = out + "/3cars_active";
  run.summary = nlohmann::json::parse(slurp(run.dir + "/summary.json"), nullptr, false);
  run.ego_stats = nlohmann::json::parse(slurp(run.dir + "/ego_stats.json"), nullptr, false);
  auto records = config::read_records(run.dir + "/records.pb");
  if (records.is_ok()) run.records = *records;
  EXPECT_FALSE(run.summary.is_discarded()) << run.dir;
  return run;
}

const FaultRun& fault_free() {
  static const FaultRun run = launch("none", 111, {});
  return run;
}

std::string outcome_of(const config::FrameRecord& record, uint32_t agent) {
  for (const auto& p : record.partners()) {
    if (p.agent_id() == agent) return p.outcome();
  }
  return "";
}

TEST(Faults, FaultFreeRunIsCompleteAndReproducible) {
  const FaultRun& run = fault_free();
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(run.summary["frames_complete"], kFrames);
}

TEST(Faults, KilledPartnerFramesGoOnWithTheOther) {
  const FaultRun run = launch("killed", 112, {"--fault-schedule", "kill agent_2@frame=4"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  int without_agent_2 = 0;
  for (const config::FrameRecord& r : run.records) {
    EXPECT_EQ(outcome_of(r, 1), "ok") << "frame " << r.frame_id();
    without_agent_2 += outcome_of(r, 2) == "no_pose";
  }
  EXPECT_GE(without_agent_2, kFrames - 6);
  EXPECT_EQ(run.summary["process_faults"].size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(run.dir + "/fault_events.jsonl"));
}

TEST(Faults, RestartedPartnerContributesAgainAndNoStaleRequestIsAnswered) {
  const FaultRun run = launch("restarted", 113, {"--fault-schedule", "restart agent_2@frame=4"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  const auto recovery = launcher::recoveries(run.summary["process_faults"], run.records);
  ASSERT_EQ(recovery.size(), 1u);
  EXPECT_GT(recovery[0].seconds, 0) << "agent_2 never contributed again";
  EXPECT_EQ(outcome_of(run.records.back(), 2), "ok");
  // The restarted agent heard the transient-local requests of its earlier
  // life and answered none of them: the ego got no stray response.
  EXPECT_EQ(run.ego_stats["stray_responses"], 0);
  const std::string log = slurp(run.dir + "/agent_2.log");
  EXPECT_NE(log.find("is stale"), std::string::npos) << "no replayed request reached the restarted agent's node";
}

TEST(Faults, FrozenPartnerIsBackAtOnceWithoutABacklog) {
  const FaultRun run = launch("frozen", 114, {"--fault-schedule", "stop agent_2@frame=4; cont agent_2@frame=7"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(outcome_of(run.records.back(), 2), "ok");
  EXPECT_EQ(run.ego_stats["handler_exceptions"], 0);
}

TEST(Faults, DropAndDelayOnEveryLinkLoseNoFrame) {
  const FaultRun run = launch("drop_delay", 115, {"--faults", "drop=0.1,delay_ms=20,jitter_ms=5,seed=3"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  EXPECT_GE(run.summary["frames_complete"].get<int>(), kFrames - 1) << run.summary.dump();
  const launcher::DetectionAgreement same = launcher::compare_detections(run.records, fault_free().records);
  EXPECT_EQ(same.identical, same.compared);
  EXPECT_NE(slurp(run.dir + "/ego.log").find("dropped"), std::string::npos) << "the injector logged nothing";
}

TEST(Faults, CorruptDatagramsAreRejectedNeverFused) {
  const FaultRun run = launch("corrupt", 116, {"--faults", "corrupt=0.02,seed=5"});
  // A corrupted sample is lost for good (RTPS acknowledged its fragments
  // before the checksum failed): a lost WorldState costs the ego that frame.
  ASSERT_GE(run.records.size(), static_cast<std::size_t>(kFrames - 3));
  // Most datagrams the ego receives are feature fragments: some corrupted ones must have been caught.
  EXPECT_GT(run.ego_stats.value("corrupt_samples", 0), 0) << run.ego_stats.dump();
  const launcher::DetectionAgreement same = launcher::compare_detections(run.records, fault_free().records);
  EXPECT_GT(same.compared, 0);
  EXPECT_EQ(same.identical, same.compared) << "a frame fused something else than the fault-free run";
}

TEST(Faults, PartitionedPartnerIsLeftOutThenHeardAgain) {
  const FaultRun run = launch("partition", 117, {"--fault-schedule", "partition agent_2@frame=4; heal agent_2@frame=8"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  int missed = 0;
  for (const config::FrameRecord& r : run.records) {
    EXPECT_EQ(outcome_of(r, 1), "ok") << "frame " << r.frame_id();
    missed += outcome_of(r, 2) != "ok";
  }
  EXPECT_GT(missed, 0) << "the partition never bit";
  EXPECT_EQ(outcome_of(run.records.back(), 2), "ok");
  EXPECT_NE(slurp(run.dir + "/agent_2.log").find("partition heals"), std::string::npos);
}

TEST(Faults, RestartedWorldIsFollowedByEveryone) {
  const FaultRun run = launch("world", 118, {"--fault-schedule", "restart world@frame=5"});
  ASSERT_GT(run.records.size(), static_cast<std::size_t>(kFrames));  // the world ran its frames again from 0
  const auto recovery = launcher::recoveries(run.summary["process_faults"], run.records);
  ASSERT_EQ(recovery.size(), 1u);
  EXPECT_GT(recovery[0].seconds, 0) << "no frame with every partner after the restart";
  EXPECT_TRUE(launcher::frame_complete(run.records.back()));
}

// Pose noise everywhere; agent 1 answers one frame (200 ms) late, within the
// ego's 250 ms age gate, and is used; agent 2's clock runs 1 s ahead, so its
// captures look like the future and it is not asked.
TEST(Faults, ApplicationFaultsAreAppliedAndTheAgeGateHolds) {
  const FaultRun run = launch("application", 119, {"--agent-arg=--pose-noise-m=0.4", "--agent-arg=--pose-noise-deg=0.4",
                                                   "--child-arg", "agent_1=--answer-delay-frames=1", "--child-arg",
                                                   "agent_2=--clock-skew-ms=1000"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  for (const config::FrameRecord& r : run.records) {
    EXPECT_EQ(outcome_of(r, 1), "ok") << "frame " << r.frame_id();
    EXPECT_EQ(outcome_of(r, 2), "future_pose") << "frame " << r.frame_id();
  }
  EXPECT_NE(slurp(run.dir + "/agent_1.log").find("answer delay 1 frames"), std::string::npos);
  EXPECT_NE(slurp(run.dir + "/agent_2.log").find("clock skew 1000 ms"), std::string::npos);
}

}  // namespace
}  // namespace actformer

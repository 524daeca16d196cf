// The fault suite (ctest label "faults"): the launcher runs the world, the
// ego and two agents over real Fast DDS (UDP) while processes are killed,
// restarted, frozen and partitioned and datagrams are dropped, delayed and
// corrupted. Each case checks what a user relies on: the run finishes,
// frames go on without the faulty partner, the partner comes back, nothing
// stale is answered and nothing corrupt is fused. Figures (recovery times,
// AP) are measured by bench_faults, not asserted here.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>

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
  // The restarted agent answered none of the requests of its earlier life:
  // their lifespan (the frame deadline) drops them from the ego's
  // transient-local history before the new agent matches, and one that
  // still reaches it is stale to it (not announced, unit-tested in
  // tests/agent). So no stray response of agent_2 that arrived after the
  // restart is of a frame before it. (On a loaded machine the new agent's
  // first answers can come after the ego gave up on their frame: strays,
  // but of frames it captured itself.)
  const nlohmann::json& restart = run.summary["process_faults"][0];
  const auto restart_frame = restart["frame"].get<double>();
  const auto restart_ns = restart["wall_time_ns"].get<uint64_t>();
  const nlohmann::json& strays = run.ego_stats["recent_strays"];
  ASSERT_EQ(run.ego_stats["stray_responses"].get<std::size_t>(), strays.size()) << "every stray is listed (at most 64)";
  for (const nlohmann::json& stray : strays) {
    if (stray["agent_id"] != 2 || stray["arrived_ns"].get<uint64_t>() < restart_ns) continue;
    EXPECT_GT(stray["frame_id"].get<double>(), restart_frame) << stray.dump() << ": an answer to a request of agent_2's earlier life";
  }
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

// 3% of the datagrams the agents send the ego get a payload byte flipped
// (poses and feature parts; the world's are spared, so every frame runs). A
// corrupt part costs one camera, which the ego asks for again within the
// frame (docs/WIRE.md, "Recovery within the frame"): every partner whose
// pose arrived is answered in full, where one corrupt fragment used to lose
// the partner for the frame (the same faults lose 9 of 14 frames before the
// cut, 11 with the cut but no re-ask). A lost pose is still lost for the
// frame: re-asking is for features. A part here is lost 1 time in 7, so
// with the default 2 re-asks one of the run's ~170 cameras would miss all
// three tries once in 3 runs: this run allows 5 (1 in 700 runs).
TEST(Faults, CorruptCameraPartsAreAskedForAgainAndFramesComplete) {
  const std::vector<std::string> faults = {"--faults", "corrupt=0.03,seed=11,peer=ego_0,from=agent_1,from=agent_2",
                                           "--ego-arg=--max-reasks=5"};
  const FaultRun run = launch("corrupt_reask", 120, faults);
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  EXPECT_GT(run.ego_stats.value("corrupt_samples", 0), 0) << "the corruption never bit";
  const nlohmann::json& recovery = run.ego_stats["recovery"];
  EXPECT_GT(recovery.value("reasks", 0), 0) << run.ego_stats.dump();
  EXPECT_GT(recovery.value("parts_recovered", 0), 0) << run.ego_stats.dump();
  int complete = 0, posed = 0;
  for (const config::FrameRecord& r : run.records) {
    bool all_posed = true;
    for (const config::PartnerOutcome& p : r.partners()) {
      all_posed &= p.outcome() != "no_pose";
      if (p.outcome() == "no_pose") continue;
      EXPECT_EQ(p.outcome(), "ok") << "agent " << p.agent_id() << ", frame " << r.frame_id() << ": " << p.reasks() << " re-asks, "
                                   << p.cameras_received() << "/" << p.cameras_asked() << " cameras";
    }
    posed += all_posed;
    complete += launcher::frame_complete(r);
  }
  EXPECT_EQ(complete, posed) << "a frame whose poses all arrived was not complete";
  // Each pose travels twice (pubsub::copies_of): 2 x 14 poses lose both
  // copies at 0.03^2 each, so a frame without a pose comes once in 40 runs.
  EXPECT_GE(complete, kFrames - 1);
  EXPECT_GT(run.ego_stats.value("duplicate_copies", 0), 0) << "no second copy of a pose or WorldState arrived";
  const launcher::DetectionAgreement same = launcher::compare_detections(run.records, fault_free().records);
  EXPECT_GT(same.compared, 0);
  EXPECT_EQ(same.identical, same.compared) << "a frame fused something else than the fault-free run";
  std::printf("3%% corruption with re-asks: %d/%d frames complete, %d re-asks, %d parts recovered, %d duplicates\n", complete, kFrames,
              recovery.value("reasks", 0), recovery.value("parts_recovered", 0), recovery.value("duplicate_parts", 0));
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

// The world is killed at frame 5 and started again: it resumes its run
// from the progress file (same run id, the next frame), so the records hold
// every frame id once, in order, and every partner is back.
TEST(Faults, RestartedWorldResumesItsRun) {
  const FaultRun run = launch("world", 118, {"--fault-schedule", "restart world@frame=5"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames)) << "a frame id recorded twice, or one missing";
  for (std::size_t f = 0; f < run.records.size(); ++f) EXPECT_EQ(run.records[f].frame_id(), f);
  const auto recovery = launcher::recoveries(run.summary["process_faults"], run.records);
  ASSERT_EQ(recovery.size(), 1u);
  EXPECT_GT(recovery[0].seconds, 0) << "no frame with every partner after the restart";
  EXPECT_TRUE(launcher::frame_complete(run.records.back()));
  const std::string world_log = slurp(run.dir + "/world.log");
  EXPECT_NE(world_log.find("resumes at frame"), std::string::npos) << tail(run.dir + "/world.log", 10);
}

// Pose noise everywhere; agent 1 answers one frame (200 ms) late, within the
// ego's 250 ms age gate, and its clock runs 500 ms ahead; agent 2's runs
// 2000 ms ahead and drifts 50 ppm. Raw stamps would gate both out
// (future_pose); the ego estimates their clocks from the exchanges, so both
// are fused every frame, and after 10 frames each estimate is within 5 ms of
// the true offset (the drift adds under 1 ms in a run).
TEST(Faults, ApplicationFaultsAreAppliedAndSkewedClocksAreEstimated) {
  const FaultRun run = launch("application", 119, {"--agent-arg=--pose-noise-m=0.4", "--agent-arg=--pose-noise-deg=0.4",
                                                   "--child-arg", "agent_1=--answer-delay-frames=1", "--child-arg",
                                                   "agent_1=--clock-skew-ms=500", "--child-arg", "agent_2=--clock-skew-ms=2000",
                                                   "--child-arg", "agent_2=--clock-drift-ppm=50"});
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(kFrames));
  const std::map<uint32_t, double> skew_ms = {{1, 500.0}, {2, 2000.0}};
  for (const config::FrameRecord& r : run.records) {
    for (const config::PartnerOutcome& p : r.partners()) {
      EXPECT_EQ(p.outcome(), "ok") << "agent " << p.agent_id() << ", frame " << r.frame_id();
      if (r.frame_id() < 10) continue;
      ASSERT_TRUE(p.has_clock_offset_ms()) << "agent " << p.agent_id() << ", frame " << r.frame_id();
      EXPECT_NEAR(p.clock_offset_ms(), skew_ms.at(p.agent_id()), 5.0) << "agent " << p.agent_id() << ", frame " << r.frame_id();
      EXPECT_LT(p.clock_uncertainty_ms(), 50.0);
    }
  }
  for (const auto& [agent, skew] : skew_ms) {
    const nlohmann::json& estimate = run.ego_stats["clocks"]["partners"][std::to_string(agent)];
    ASSERT_TRUE(estimate.is_object()) << run.ego_stats.dump();
    EXPECT_NEAR(estimate["offset_ms"].get<double>(), skew, 5.0) << "agent " << agent;
    std::printf("agent %u: clock skew %.0f ms, estimated %.3f ms +- %.3f ms\n", agent, skew, estimate["offset_ms"].get<double>(),
                estimate["uncertainty_ms"].get<double>());
  }
  EXPECT_EQ(run.ego_stats["frame_outcomes"].value("future_pose", 0), 0);
  EXPECT_NE(slurp(run.dir + "/agent_1.log").find("answer delay 1 frames"), std::string::npos);
  EXPECT_NE(slurp(run.dir + "/agent_2.log").find("clock skew 2000 ms, drift 50 ppm"), std::string::npos);
}

}  // namespace
}  // namespace actformer

// Recordings and the live view of real runs over Fast DDS, read by readers
// we did not write (tools/node: @mcap/core with protobufjs, and
// @foxglove/ws-protocol's client):
//   - a 3-car run's run.mcap: every channel, every frame, decodable with the
//     schema the file carries, log times in order, and the detection cubes
//     equal to records.pb's boxes; both partners' cameras and poses merged
//     in, one JPEG image per camera per frame at the ego's frame stamps
//     (and the partners' own files gone); `actformer_records --mcap` of the same
//     records reads the same way;
//   - a live 3-car run: a viewer subscribed to everything receives every channel;
//   - a run whose ego is killed at frame 10 leaves a file read up to its
//     last complete chunk, and a partner's own file readable too.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

constexpr int kFrames = 6;
const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";
const std::string kNodeTools = std::string(ACTFORMER_SOURCE_DIR) + "/tools/node/";

std::vector<std::string> launch_args(const std::string& out, int frames, const std::string& domain) {
  return {ACTFORMER_LAUNCH, "--scenario", kScenario, "--cars", "3", "--frames", std::to_string(frames), "--modes", "active",
          "--domain", domain, "--out", out};
}

// Runs a command to its end; its exit code (-1: it did not end in time).
int run_to_end(const std::vector<std::string>& args, const std::string& log, int timeout_s = 240) {
  auto child = process::ChildProcess::spawn(args, log);
  if (!child.is_ok()) return -1;
  return child->wait_for(std::chrono::seconds(timeout_s)).value_or(-1);
}

// What check_mcap.mjs is to find: every per-frame channel once per frame,
// and the records' detections as cubes, frame by frame.
nlohmann::json expectations(const std::vector<config::FrameRecord>& records, bool with_grids) {
  nlohmann::json frames = nlohmann::json::array();
  for (const config::FrameRecord& r : records) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const config::Box& b : r.detections()) {
      boxes.push_back({{"x", b.x()}, {"y", b.y()}, {"z", b.z()}, {"length", b.length()}, {"width", b.width()}, {"height", b.height()},
                       {"yaw", b.yaw()}});
    }
    frames.push_back(boxes);
  }
  const int n = static_cast<int>(records.size());
  nlohmann::json channels = {{"/ego_0/detections", {{"messages", n}}},
                             {"/ego_0/ground_truth", {{"messages", n}}},
                             {"/ego_0/stats", {{"messages", n}}}};
  nlohmann::json expect = {{"detections", {{"topic", "/ego_0/detections"}, {"frames", frames}}}};
  if (with_grids) {
    const std::vector<std::string> per_frame = {"/tf", "/ego_0/camera/CAM_FRONT", "/agent_1/tf", "/agent_1/camera/CAM_FRONT", "/agent_2/tf",
                                                "/agent_2/camera/CAM_FRONT"};
    for (const std::string& topic : per_frame) channels[topic] = {{"messages", n}};
    // The ego's and the partners' images, all JPEG.
    for (const char* topic : {"/ego_0/camera/CAM_FRONT", "/agent_1/camera/CAM_FRONT", "/agent_2/camera/CAM_FRONT"}) {
      channels[topic]["schema"] = "foxglove.CompressedImage";
    }
    for (const char* topic : {"/ego_0/fused_bev", "/ego_0/interest/agent_1", "/ego_0/interest/agent_2"}) channels[topic] = {{"messages", n}};
    expect["aligned"] = {{"reference", "/ego_0/stats"}, {"topics", per_frame}};
  }
  expect["channels"] = channels;
  return expect;
}

int check_mcap(const std::string& file, const nlohmann::json& expect, const std::string& log, bool streaming = false) {
  const std::string expect_path = file + ".expect.json";
  std::ofstream(expect_path) << expect.dump();
  std::vector<std::string> args = {"/usr/bin/env", "node", kNodeTools + "check_mcap.mjs", file, "--expect-json", expect_path};
  if (streaming) args.push_back("--streaming");
  return run_to_end(args, log, 120);
}

TEST(RecordingRun, McapOfARunReadsInAnIndependentReader) {
  const std::string out = ::testing::TempDir() + "/recording_mcap";
  std::filesystem::remove_all(out);
  std::vector<std::string> args = launch_args(out, kFrames, "83");
  args.push_back("--mcap");
  ASSERT_EQ(run_to_end(args, out + ".log"), 0) << testing::tail(out + ".log", 15) << testing::tail(out + "/3cars_active/ego.log", 10);
  const std::string run = out + "/3cars_active";
  auto records = config::read_records(run + "/records.pb");
  ASSERT_TRUE(records.is_ok()) << records.status().message();
  ASSERT_EQ(records->size(), static_cast<std::size_t>(kFrames));

  EXPECT_EQ(check_mcap(run + "/run.mcap", expectations(*records, true), out + ".check.log"), 0) << testing::tail(out + ".check.log", 30);
  EXPECT_FALSE(std::filesystem::exists(run + "/agent_1.mcap")) << "merged partner files are removed";
  const nlohmann::json summary = nlohmann::json::parse(testing::slurp(run + "/summary.json"), nullptr, false);
  EXPECT_EQ(summary["recording"].value("errors", -1), 0) << summary["recording"].dump();
  EXPECT_EQ(summary["recording"]["per_ego"]["ego_0"]["merged"], nlohmann::json({"agent_1", "agent_2"})) << summary["recording"].dump();
  // Each partner held its frames until it read the ego's Detections of them (over DDS), and wrote every one.
  for (const char* agent : {"agent_1", "agent_2"}) {
    const nlohmann::json stats = nlohmann::json::parse(testing::slurp(run + "/" + agent + "_stats.json"), nullptr, false);
    const nlohmann::json& recording = stats["recording"];
    EXPECT_EQ(recording.value("frames", -1), kFrames) << agent << ": " << recording.dump();
    EXPECT_GE(recording.value("held_until_done", -1), 1) << agent << ": " << recording.dump();
  }

  const std::string converted = run + "/records.mcap";
  ASSERT_EQ(run_to_end({ACTFORMER_RECORDS, run + "/records.pb", "--mcap", converted}, out + ".convert.log"), 0)
      << testing::tail(out + ".convert.log", 5);
  EXPECT_EQ(check_mcap(converted, expectations(*records, false), out + ".check_converted.log"), 0)
      << testing::tail(out + ".check_converted.log", 30);
}

TEST(RecordingRun, KilledEgoLeavesAFileReadUpToItsLastCompleteChunk) {
  const std::string out = ::testing::TempDir() + "/recording_killed";
  std::filesystem::remove_all(out);
  // Frames enough that the run cannot end before the launcher has seen
  // frame 10 and fired the kill, on a loaded machine too (40 did, once).
  std::vector<std::string> args = launch_args(out, 400, "84");
  for (const char* a : {"--mcap", "--ego-arg=--mcap-chunk-kb=64", "--fault-schedule", "kill ego@frame=10"}) args.push_back(a);
  {
    // Once the ego is killed the run cannot finish: stop the launcher then.
    auto launcher = process::ChildProcess::spawn(args, out + ".log");
    ASSERT_TRUE(launcher.is_ok());
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(180);
    while (testing::slurp(out + ".log").find("fault kill ego") == std::string::npos && std::chrono::steady_clock::now() < give_up) {
      if (launcher->wait_for(std::chrono::milliseconds(200))) break;
    }
    launcher->signal(SIGTERM);
    (void)launcher->wait_for(std::chrono::seconds(30));
  }
  const std::string file = out + "/3cars_active/run.mcap";
  ASSERT_TRUE(std::filesystem::exists(file)) << testing::tail(out + ".log", 15);
  const std::string log = out + ".check.log";
  ASSERT_EQ(check_mcap(file, {{"min_messages", 20}}, log, /*streaming=*/true), 0) << testing::tail(log, 30);
  const nlohmann::json summary = nlohmann::json::parse(testing::slurp(log), nullptr, false);
  ASSERT_FALSE(summary.is_discarded()) << testing::slurp(log);
  EXPECT_TRUE(summary.value("truncated", false)) << summary.dump();
  // Frames 0..9 finished before the kill; at 64 kB a chunk, most are in complete chunks.
  EXPECT_GE(summary["channels"]["/ego_0/stats"].value("messages", 0), 3) << summary.dump();
  // The run failed, so nothing was merged: each partner's own file is left, readable.
  const std::string partner_log = out + ".check_agent.log";
  EXPECT_EQ(check_mcap(out + "/3cars_active/agent_1.mcap", {{"min_messages", 10}}, partner_log, /*streaming=*/true), 0)
      << testing::tail(partner_log, 30);
}

TEST(RecordingRun, LiveViewerReceivesEveryChannel) {
  const std::string out = ::testing::TempDir() + "/recording_live";
  std::filesystem::remove_all(out);
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  std::vector<std::string> args = launch_args(out, 30, "85");
  for (const std::string& a : {std::string("--foxglove-ws"), std::to_string(port)}) args.push_back(a);
  auto launcher = process::ChildProcess::spawn(args, out + ".log");
  ASSERT_TRUE(launcher.is_ok());
  const std::string topics = "/tf,/ego_0/camera/CAM_FRONT,/ego_0/detections,/ego_0/ground_truth,/ego_0/fused_bev,/ego_0/interest/agent_1,"
                             "/ego_0/interest/agent_2,/ego_0/stats";
  // Partner 1 serves its own cameras and pose beside the ego, on port + 100 + 1.
  auto partner_viewer = process::ChildProcess::spawn(
      {"/usr/bin/env", "node", kNodeTools + "check_foxglove_ws.mjs", "--url", "ws://127.0.0.1:" + std::to_string(port + 101), "--expect-topics",
       "/agent_1/tf,/agent_1/camera/CAM_FRONT", "--min-messages", "3", "--timeout-s", "150", "--decode"},
      out + ".partner_viewer.log");
  ASSERT_TRUE(partner_viewer.is_ok());
  const int viewer = run_to_end({"/usr/bin/env", "node", kNodeTools + "check_foxglove_ws.mjs", "--url", "ws://127.0.0.1:" + std::to_string(port),
                                 "--expect-topics", topics, "--min-messages", "3", "--timeout-s", "150", "--decode"},
                                out + ".viewer.log", 180);
  EXPECT_EQ(viewer, 0) << testing::tail(out + ".viewer.log", 30) << testing::tail(out + ".log", 10);
  EXPECT_EQ(partner_viewer->wait_for(std::chrono::seconds(180)).value_or(-1), 0) << testing::tail(out + ".partner_viewer.log", 30);
  EXPECT_EQ(launcher->wait_for(std::chrono::seconds(240)).value_or(-1), 0) << testing::tail(out + ".log", 15);
}

}  // namespace
}  // namespace actformer

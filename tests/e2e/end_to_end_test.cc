// End to end over real Fast DDS: the launcher runs the world, the ego and two
// agents (3 cars, 20 lockstep frames, small images) in all four modes.
// Every frame completes, every partner answers, bytes per frame order as
// active < all_hit < feature_map, and AP@0.5 with partners beats single.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include <sys/wait.h>
#include <csignal>

#include <nlohmann/json.hpp>

#include "common/process/child_process.h"

namespace actformer {
namespace {

TEST(EndToEnd, ThreeCarsAllModesOverDds) {
  const std::string out = ::testing::TempDir() + "/e2e_run";
  std::filesystem::remove_all(out);
  auto launch = process::ChildProcess::spawn({ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt",
                                              "--cars", "3", "--frames", "20", "--out", out, "--domain", "71",
                                              "--deadline-ms", "20000"},  // a loaded CI machine must not turn into timeouts
                                             ::testing::TempDir() + "/e2e_launch.log");
  ASSERT_TRUE(launch.is_ok());
  ASSERT_EQ(launch->wait_for(std::chrono::seconds(300)), 0) << "see " << ::testing::TempDir() << "/e2e_launch.log";

  std::ifstream in(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  for (const char* key : {"mode", "n_cars", "frames", "frames_complete", "ap50", "ap70", "n_ori_per_frame", "n_act_per_frame",
                          "bytes_per_frame", "latency_ms"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  std::map<std::string, nlohmann::json> by_mode;
  for (const nlohmann::json& run : summary["runs"]) by_mode[run["mode"]] = run;
  ASSERT_EQ(by_mode.size(), 4u);
  for (const auto& [mode, run] : by_mode) {
    EXPECT_EQ(run["frames_complete"], 20) << mode;
    EXPECT_EQ(run["frames_recorded"], 20) << mode;
    for (const auto& [outcome, count] : run["partner_outcomes"].items()) {
      EXPECT_TRUE(outcome == "ok" || outcome == "not_asked") << mode << ": " << count << " x " << outcome;
    }
  }
  EXPECT_EQ(by_mode["active"]["partner_outcomes"]["ok"], 40) << "two partners answered every frame";
  auto bytes = [&](const char* mode) { return by_mode[mode]["bytes_per_frame"]["total"].get<double>(); };
  EXPECT_LT(bytes("active"), bytes("all_hit"));
  EXPECT_LT(bytes("all_hit"), bytes("feature_map"));
  EXPECT_EQ(bytes("single"), 0.0);  // no agents run in single mode: see EgoProtocol.SingleModeAsksNobody... for the real check
  EXPECT_LT(by_mode["active"]["n_act_per_frame"].get<double>(), by_mode["active"]["n_ori_per_frame"].get<double>());
  const double single = by_mode["single"]["ap50"];
  EXPECT_GT(by_mode["active"]["ap50"].get<double>(), single);
  EXPECT_GT(by_mode["all_hit"]["ap50"].get<double>(), single);
  EXPECT_TRUE(std::filesystem::exists(out + "/3cars_active/png/frame_00000_bev.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/3cars_active/ego.log"));
  EXPECT_TRUE(std::filesystem::exists(out + "/tables.md"));
  // The ego waits until its last FrameDone is acknowledged before it exits:
  // the world never waits out a lockstep timeout for it (once, under load, it
  // did, and the launcher then blamed an agent).
  for (const auto& [mode, run] : by_mode) {
    std::ifstream log(out + "/3cars_" + mode + "/world.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("(0 lockstep timeouts"), std::string::npos) << mode << ": see " << out << "/3cars_" << mode << "/world.log";
  }
}

// SIGINT on the launcher stops every child it started: none is left running.
// A bad name is refused when the command line is parsed: before the
// active run would start (it used to run whole, then the ego refused 'bogus').
TEST(EndToEnd, ABadModeIsRefusedBeforeAnyProcessStarts) {
  const std::string out = ::testing::TempDir() + "/e2e_bogus";
  std::filesystem::remove_all(out);
  const std::string log = ::testing::TempDir() + "/e2e_bogus.log";
  auto launch = process::ChildProcess::spawn({ACTFORMER_LAUNCH, "--modes", "active,bogus", "--out", out}, log);
  ASSERT_TRUE(launch.is_ok());
  EXPECT_NE(launch->wait_for(std::chrono::seconds(30)), 0);
  EXPECT_FALSE(std::filesystem::exists(out)) << "a run started";
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("got 'bogus'"), std::string::npos) << text;
}

TEST(EndToEnd, InterruptStopsEveryChild) {
  const std::string out = ::testing::TempDir() + "/e2e_interrupt";
  std::filesystem::remove_all(out);
  auto launch = process::ChildProcess::spawn({ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt",
                                              "--cars", "3", "--frames", "100000", "--modes", "active", "--realtime", "--out", out,
                                              "--domain", "72"},
                                             ::testing::TempDir() + "/e2e_interrupt.log");
  ASSERT_TRUE(launch.is_ok());
  std::this_thread::sleep_for(std::chrono::seconds(4));
  launch->signal(SIGINT);
  EXPECT_EQ(launch->wait_for(std::chrono::seconds(20)), 130);
  // No process of this run's domain survives.
  const int survivors = std::system("pgrep -f -- '--domain 7[2]' > /dev/null");
  EXPECT_NE(WEXITSTATUS(survivors), 0) << "children of the interrupted run are still running";
  EXPECT_TRUE(std::filesystem::exists(out + "/3cars_active/agent_1.log"));
}

}  // namespace
}  // namespace actformer

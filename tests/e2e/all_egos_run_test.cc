// Every vehicle an ego, over real Fast DDS: three vehicle processes
// (actformer_vehicle: an agent and an ego over one capture), each asking the
// other two. Every ego fuses both partners in every frame, each frame is
// captured once per vehicle, and the world waits for all three FrameDones.
// One id given twice is refused, by the launcher and by the world; an ego
// killed at N = 5 does not stop the others: the world stops waiting for it,
// and the others give up on its pose at their (lockstep default) deadline.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "common/process/child_process.h"

namespace actformer {
namespace {

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json launch(const std::string& name, std::vector<std::string> extra, int expected_exit = 0) {
  const std::string out = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt",
                                   "--modes", "active", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  auto run = process::ChildProcess::spawn(args, out + ".log");
  EXPECT_TRUE(run.is_ok());
  if (!run.is_ok()) return {};
  EXPECT_EQ(run->wait_for(std::chrono::seconds(300)), expected_exit) << "see " << out << ".log";
  if (expected_exit != 0) return {{"log", text_of(out + ".log")}};
  std::ifstream in(out + "/summary.json");
  nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  summary["out"] = out;
  return summary;
}

TEST(AllEgos, ThreeVehiclesEachFuseBothPartnersEveryFrame) {
  const nlohmann::json s = launch("all_egos_3", {"--cars", "3", "--frames", "10", "--egos", "all", "--domain", "91", "--deadline-ms", "20000"});
  ASSERT_TRUE(s.contains("per_ego")) << s.dump();
  ASSERT_EQ(s["per_ego"].size(), 3u);
  for (const nlohmann::json& ego : s["per_ego"]) {
    const std::string id = std::to_string(ego["ego_id"].get<int>());
    EXPECT_EQ(ego["frames_recorded"], 10) << "ego " << id;
    EXPECT_EQ(ego["frames_complete"], 10) << "ego " << id;
    EXPECT_EQ(ego["partner_outcomes"].value("ok", 0), 20) << "ego " << id << ": both partners, every frame: " << ego.dump();
    EXPECT_GT(ego["bytes_in_per_frame"].get<double>(), 0) << "ego " << id;
    const std::string dir = s["out"].get<std::string>() + "/3cars_active" + (id == "0" ? "" : "/ego_" + id);
    std::ifstream in(dir + "/ego_stats.json");
    const nlohmann::json stats = nlohmann::json::parse(in, nullptr, false);
    ASSERT_FALSE(stats.is_discarded()) << dir;
    EXPECT_EQ(stats["ego_id"], ego["ego_id"]);
    EXPECT_EQ(stats["capture"]["captures"], 10) << "ego " << id << ": one render and backbone pass a frame for both roles";
    EXPECT_GE(stats["capture"]["shared"].get<int>(), 10) << "ego " << id;
  }
  EXPECT_NE(s["egos_mean"].value("ap50", -1.0), -1.0);
  EXPECT_GT(s["all_egos"]["bytes_per_frame"].get<double>(), s["bytes_per_frame"]["total"].get<double>());
  const std::string run = s["out"].get<std::string>() + "/3cars_active";
  EXPECT_NE(text_of(run + "/world.log").find("(0 lockstep timeouts"), std::string::npos) << run << "/world.log";
  for (const char* child : {"vehicle_0", "vehicle_1", "vehicle_2"}) {
    EXPECT_TRUE(std::filesystem::exists(run + "/" + child + ".log")) << child;
  }
  for (const char* node : {"agent_0", "ego_0", "agent_2", "ego_2"}) {
    EXPECT_TRUE(std::filesystem::exists(run + "/" + node + ".traffic.json")) << node;
  }
}

TEST(AllEgos, OneIdTwiceIsRefusedByTheLauncher) {
  const nlohmann::json s = launch("all_egos_twice", {"--cars", "3", "--frames", "2", "--egos", "1,1"}, 2);
  EXPECT_NE(s.value("log", "").find("named twice"), std::string::npos) << s.value("log", "");
}

// Two processes that both claim ego_1 (started by hand, past the launcher):
// the world names the id and refuses to run.
TEST(AllEgos, OneIdTwiceIsRefusedByTheWorld) {
  const std::string dir = ::testing::TempDir() + "/all_egos_world_twice";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";
  const std::vector<std::string> common = {"--scenario", scenario, "--domain", "92", "--transport", "udp"};
  std::vector<process::ChildProcess> egos;
  for (int i = 0; i < 2; ++i) {
    // Active: each waits for partners nobody runs, so the world's gate stays
    // shut until its start timeout, by when it has seen both egos.
    std::vector<std::string> args = {ACTFORMER_EGO, "--id", "1", "--mode", "active", "--idle-exit", "30"};
    args.insert(args.end(), common.begin(), common.end());
    auto ego = process::ChildProcess::spawn(args, dir + "/ego_" + std::to_string(i) + ".log");
    ASSERT_TRUE(ego.is_ok());
    egos.push_back(std::move(ego).value());
  }
  std::vector<std::string> args = {ACTFORMER_WORLD, "--lockstep", "--egos", "1", "--wait-for", "ego_1", "--start-timeout", "10", "--frames", "3"};
  args.insert(args.end(), common.begin(), common.end());
  auto world = process::ChildProcess::spawn(args, dir + "/world.log");
  ASSERT_TRUE(world.is_ok());
  EXPECT_EQ(world->wait_for(std::chrono::seconds(60)), 2) << dir << "/world.log";
  EXPECT_NE(text_of(dir + "/world.log").find("ego_1 joined more than once"), std::string::npos) << text_of(dir + "/world.log");
}

TEST(AllEgos, AKilledEgoDoesNotStopTheOthers) {
  const nlohmann::json s = launch("all_egos_kill", {"--cars", "5", "--frames", "10", "--egos", "all", "--domain", "93",
                                                   "--image-size", "160", "--fault-schedule", "kill vehicle_3@frame=4"});
  ASSERT_TRUE(s.contains("per_ego")) << s.dump();
  for (const nlohmann::json& ego : s["per_ego"]) {
    if (ego["ego_id"] == 3) continue;
    EXPECT_EQ(ego["frames_recorded"], 10) << ego.dump();
  }
  const std::string world_log = text_of(s["out"].get<std::string>() + "/5cars_active/world.log");
  EXPECT_NE(world_log.find("ego_3 left the run"), std::string::npos) << world_log;
}

}  // namespace
}  // namespace actformer

// A run whose processes are hosts of their own, as in a compose scenario:
// `actformer_launch --only NAME` for the world, the ego and two replicas of
// agent_auto, and `--attach` as the conductor, each a process of its own
// over UDP. Its summary equals a localhost run of the same scenario and
// seed, and the replicas took distinct agent ids.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "common/process/child_process.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// The run's settings as a compose file sets them: in the environment.
std::vector<std::string> run_env(const std::string& out, const std::string& domain) {
  return {"/usr/bin/env", "ACTFORMER_TRANSPORT=udp", "ACTFORMER_DOMAIN=" + domain, "ACTFORMER_OUT=" + out, "ACTFORMER_MODES=active",
          "ACTFORMER_FRAMES=8", "ACTFORMER_CARS=3", "ACTFORMER_SCENARIO=" + kScenario};
}

TEST(HostsOfTheirOwn, ConductedRunEqualsTheLocalhostRun) {
  const std::string out = ::testing::TempDir() + "/hosts_run", local = ::testing::TempDir() + "/hosts_local";
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(local);
  std::vector<process::ChildProcess> hosts;
  for (const std::string role : {"--attach", "world", "ego", "agent_auto", "agent_auto"}) {
    std::vector<std::string> argv = run_env(out, "73");
    argv.push_back(ACTFORMER_LAUNCH);
    if (role == "--attach") argv.push_back(role);
    else argv.insert(argv.end(), {"--only", role});
    auto host = process::ChildProcess::spawn(argv, ::testing::TempDir() + "/hosts_" + std::to_string(hosts.size()) + ".log");
    ASSERT_TRUE(host.is_ok());
    hosts.push_back(std::move(host).value());
  }
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    EXPECT_EQ(hosts[i].wait_for(std::chrono::seconds(180)), 0) << "see " << ::testing::TempDir() << "/hosts_" << i << ".log";
  }
  std::vector<std::string> argv = run_env(local, "74");
  argv.push_back(ACTFORMER_LAUNCH);
  auto launch = process::ChildProcess::spawn(argv, ::testing::TempDir() + "/hosts_local.log");
  ASSERT_TRUE(launch.is_ok());
  ASSERT_EQ(launch->wait_for(std::chrono::seconds(180)), 0) << "see " << ::testing::TempDir() << "/hosts_local.log";

  const nlohmann::json conducted = read_json(out + "/3cars_active/summary.json");
  const nlohmann::json localhost = read_json(local + "/3cars_active/summary.json");
  ASSERT_FALSE(conducted.is_discarded());
  ASSERT_FALSE(localhost.is_discarded());
  EXPECT_EQ(conducted["frames_complete"], 8);
  EXPECT_EQ(conducted["partner_outcomes"]["ok"], 16) << "both partners answered every frame";
  for (const char* key : {"ap50", "ap70", "n_ori_per_frame", "n_act_per_frame"}) {
    EXPECT_DOUBLE_EQ(conducted[key].get<double>(), localhost[key].get<double>()) << key;
  }
  for (const char* key : {"request", "response"}) {
    EXPECT_DOUBLE_EQ(conducted["bytes_per_frame"][key].get<double>(), localhost["bytes_per_frame"][key].get<double>()) << key;
  }
  std::set<std::string> claimed;
  for (const auto& entry : std::filesystem::directory_iterator(out + "/3cars_active/agent_ids")) claimed.insert(entry.path().filename());
  EXPECT_EQ(claimed, (std::set<std::string>{"agent_1", "agent_2"}));
  EXPECT_TRUE(std::filesystem::exists(out + "/3cars_active/png/frame_00000_bev.png"));
}

// A process name that is not part of the run is an error that names the choices.
TEST(HostsOfTheirOwn, UnknownProcessIsRefused) {
  const std::string out = ::testing::TempDir() + "/hosts_unknown";
  std::vector<std::string> argv = run_env(out, "75");
  argv.insert(argv.end(), {ACTFORMER_LAUNCH, "--only", "agent_7"});
  const std::string log = ::testing::TempDir() + "/hosts_unknown.log";
  auto host = process::ChildProcess::spawn(argv, log);
  ASSERT_TRUE(host.is_ok());
  EXPECT_EQ(host->wait_for(std::chrono::seconds(30)), 2);
  EXPECT_NE(testing::slurp(log).find("'agent_7' is not a process of this run"), std::string::npos) << testing::slurp(log);
}

// Every host of a run must write into the one folder they share: without
// --out (or ACTFORMER_OUT) each would make its own.
TEST(HostsOfTheirOwn, NeedASharedRunFolder) {
  const std::string log = ::testing::TempDir() + "/hosts_no_out.log";
  auto host = process::ChildProcess::spawn({"/usr/bin/env", "-u", "ACTFORMER_OUT", ACTFORMER_LAUNCH, "--only", "world"}, log);
  ASSERT_TRUE(host.is_ok());
  EXPECT_EQ(host->wait_for(std::chrono::seconds(30)), 2);
  EXPECT_NE(testing::slurp(log).find("need --out (or ACTFORMER_OUT)"), std::string::npos) << testing::slurp(log);
}

}  // namespace
}  // namespace actformer

// The run folder a run shares between hosts: exclusive agent id claims, the
// scenario written whole, and the tables read back from the run summaries.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <google/protobuf/text_format.h>

#include "sim_harness/launcher/child_commands.h"
#include "sim_harness/launcher/sweep_report.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "tests/support/slurp.h"

namespace actformer::launcher {
namespace {

std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(AgentIdClaims, ConcurrentClaimersGetDistinctIdsUntilNoneIsLeft) {
  const std::string dir = fresh_dir("claims");
  constexpr int kAgents = 8;
  std::vector<int> ids(kAgents, 0);
  std::vector<std::thread> claimers;
  for (int i = 0; i < kAgents; ++i) {
    claimers.emplace_back([&, i] {
      auto id = claim_agent_id(dir, kAgents, "host" + std::to_string(i));
      ids[i] = id.is_ok() ? *id : -1;
    });
  }
  for (std::thread& t : claimers) t.join();
  EXPECT_EQ(std::set<int>(ids.begin(), ids.end()), (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  auto extra = claim_agent_id(dir, kAgents, "one too many");
  ASSERT_FALSE(extra.is_ok());
  EXPECT_NE(extra.status().message().find("all 8 agent ids"), std::string::npos) << extra.status().message();
  EXPECT_NE(testing::slurp(dir + "/agent_ids/agent_1").find("host"), std::string::npos);
}

// A claim of this host whose process is gone, or is this process, comes
// back (a restarted container); one whose process lives is another agent's.
TEST(AgentIdClaims, OnlyAClaimWhoseProcessIsGoneIsTakenBack) {
  const std::string dir = fresh_dir("reclaims");
  std::filesystem::create_directories(dir + "/agent_ids");
  std::ofstream(dir + "/agent_ids/agent_1") << "vehicle-a 1\n";        // pid 1 lives: another process's
  std::ofstream(dir + "/agent_ids/agent_2") << "vehicle-b 999999999\n";  // another host's
  std::ofstream(dir + "/agent_ids/agent_3") << "vehicle-a 999999999\n";  // this host's, gone
  auto id = claim_agent_id(dir, 4, "vehicle-a");
  ASSERT_TRUE(id.is_ok()) << id.status().message();
  EXPECT_EQ(*id, 3);
  auto again = claim_agent_id(dir, 4, "vehicle-a");  // now it holds this process's pid
  ASSERT_TRUE(again.is_ok());
  EXPECT_EQ(*again, 3);
  auto other = claim_agent_id(dir, 4, "vehicle-c");
  ASSERT_TRUE(other.is_ok());
  EXPECT_EQ(*other, 4);
}

TEST(RunScenario, WrittenWholeAndReadableAsTheSameScenario) {
  RunSpec spec;
  spec.out_dir = fresh_dir("scenario") + "/5cars_active";
  spec.scenario = with_cars(*sim::load_scenario("intersection"), 3);
  auto path = write_scenario(spec);
  ASSERT_TRUE(path.is_ok()) << path.status().message();
  config::Scenario back;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(testing::slurp(*path), &back));
  EXPECT_EQ(back.connected().count(), 3);
  EXPECT_EQ(back.SerializeAsString(), spec.scenario.SerializeAsString());
  for (const auto& entry : std::filesystem::directory_iterator(spec.out_dir)) {
    EXPECT_EQ(entry.path().filename(), "scenario.pbtxt") << "no temporary file is left behind";
  }
}

void write_summary(const std::string& dir, const std::string& mode, int cars) {
  const std::string run = dir + "/" + std::to_string(cars) + "cars_" + mode;
  std::filesystem::create_directories(run);
  std::ofstream(run + "/summary.json") << nlohmann::json{{"mode", mode}, {"n_cars", cars}}.dump();
}

TEST(RunSummaries, ReadByCarsThenModeOrder) {
  const std::string dir = fresh_dir("summaries");
  write_summary(dir, "feature_map", 5);
  write_summary(dir, "active", 5);
  write_summary(dir, "single", 5);
  write_summary(dir, "active", 3);
  std::filesystem::create_directories(dir + "/png");  // not a run
  auto runs = read_run_summaries(dir);
  ASSERT_TRUE(runs.is_ok()) << runs.status().message();
  std::vector<std::string> order;
  for (const nlohmann::json& r : *runs) order.push_back(std::to_string(r["n_cars"].get<int>()) + r["mode"].get<std::string>());
  EXPECT_EQ(order, (std::vector<std::string>{"3active", "5single", "5active", "5feature_map"}));
}

TEST(RunSummaries, ABrokenSummaryIsNamed) {
  const std::string dir = fresh_dir("broken_summaries");
  std::filesystem::create_directories(dir + "/5cars_active");
  std::ofstream(dir + "/5cars_active/summary.json") << "{\"mode\": ";
  auto runs = read_run_summaries(dir);
  ASSERT_FALSE(runs.is_ok());
  EXPECT_NE(runs.status().message().find("5cars_active/summary.json: not a run summary"), std::string::npos) << runs.status().message();
}

}  // namespace
}  // namespace actformer::launcher

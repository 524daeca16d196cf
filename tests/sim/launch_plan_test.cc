// The launcher's plan, before any process starts: names and numbers refused
// when parsed, the runs of a sweep and their folders, the sweep scenario
// beyond the main one's spawns, and the transport a run needs.

#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/vocabulary.h"
#include "sim_harness/launcher/launch_plan.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::launcher {
namespace {

bool parse(LaunchFlags& flags, std::vector<std::string> args, std::string* error = nullptr) {
  CLI::App app;
  add_launch_flags(app, flags);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

// Loads built-in scenarios and remembers which were asked for.
struct Loader {
  std::vector<std::string> asked;
  ScenarioLoader fn() {
    return [this](const std::string& name) {
      asked.push_back(name);
      return sim::load_scenario(name);
    };
  }
};

std::vector<std::string> folders(const std::vector<PlannedRun>& runs) {
  std::vector<std::string> names;
  for (const PlannedRun& r : runs) names.push_back(std::filesystem::path(r.spec.out_dir).filename().string());
  return names;
}

TEST(LaunchPlan, ABadModeIsRefusedBeforeAnythingRuns) {
  LaunchFlags flags;
  std::string error;
  EXPECT_FALSE(parse(flags, {"--modes", "active,bogus"}, &error));
  EXPECT_NE(error.find("mode must be single, all_hit, active or feature_map, got 'bogus'"), std::string::npos) << error;
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--codec", "fp8"}, {"--sweep-cars", "3,x"}, {"--sweep-cars", "0"}, {"--sweep-eps", "1.5"}, {"--transport", "tcp"}}) {
    LaunchFlags f;
    EXPECT_FALSE(parse(f, args)) << args[0] << " " << args[1];
  }
  LaunchFlags unparsed;  // the plan refuses what a caller set by hand, too
  unparsed.modes = "active,bogus";
  Loader loader;
  EXPECT_FALSE(plan_launch(unparsed, loader.fn()).is_ok());
}

TEST(LaunchPlan, TheDefaultIsEveryModeOnTheScenariosCars) {
  LaunchFlags flags;
  ASSERT_TRUE(parse(flags, {"--out", "/tmp/x"}));
  Loader loader;
  auto plan = plan_launch(flags, loader.fn());
  ASSERT_TRUE(plan.is_ok()) << plan.status().message();
  EXPECT_EQ(folders(plan->runs), (std::vector<std::string>{"5cars_single", "5cars_all_hit", "5cars_active", "5cars_feature_map"}));
  EXPECT_EQ(plan->runs[2].spec.out_dir, "/tmp/x/5cars_active");
  EXPECT_EQ(plan->runs[2].spec.mode, config::MODE_ACTIVE);
  EXPECT_EQ(plan->runs[2].spec.scenario.frames(), 20);
  EXPECT_EQ(plan->runs[2].spec.codec, msg::CODEC_FP16);
  EXPECT_TRUE(plan->eps_runs.empty());
}

TEST(LaunchPlan, ASweepSkipsAskingModesForOneCarAndScalesBeyondTheSpawns) {
  LaunchFlags flags;
  ASSERT_TRUE(parse(flags, {"--modes", "all_hit,active", "--sweep-cars", "1,3,9", "--sweep-eps", "0.05,0.2", "--out", "o"}));
  Loader loader;
  auto plan = plan_launch(flags, loader.fn());
  ASSERT_TRUE(plan.is_ok()) << plan.status().message();
  EXPECT_EQ(folders(plan->runs), (std::vector<std::string>{"1cars_active", "3cars_all_hit", "3cars_active", "9cars_all_hit", "9cars_active"}));
  EXPECT_EQ(loader.asked, (std::vector<std::string>{"intersection", "scale"}));  // 9 > the intersection's 5 spawns
  EXPECT_EQ(plan->runs.back().spec.scenario.connected().count(), 9);
  EXPECT_EQ(plan->runs.back().spec.scenario.frames(), 20);  // the sweep scenario prepared like the main one
  EXPECT_EQ(folders(plan->eps_runs), (std::vector<std::string>{"eps_0.05", "eps_0.2"}));
  EXPECT_DOUBLE_EQ(plan->eps_runs[1].spec.eps, 0.2);
  EXPECT_EQ(plan->eps_runs[1].spec.scenario.connected().count(), 1);  // at the first car count
}

TEST(LaunchPlan, HostsOfTheirOwnNeedOneRunAndAFolder) {
  LaunchFlags flags;
  ASSERT_TRUE(parse(flags, {"--only", "world", "--modes", "active"}));
  Loader loader;
  EXPECT_FALSE(plan_launch(flags, loader.fn()).is_ok());
  flags.out = "shared";
  EXPECT_TRUE(plan_launch(flags, loader.fn()).is_ok());
  flags.modes = "active,single";
  EXPECT_FALSE(plan_launch(flags, loader.fn()).is_ok());
}

TEST(LaunchPlan, FaultsPartitionsLinksAndSecurityNeedUdpUnlessTold) {
  using Kind = pubsub::TransportConfig::Kind;
  LaunchFlags flags;
  EXPECT_EQ(choose_transport(flags, false, Kind::kSharedMemory), Kind::kSharedMemory);
  EXPECT_EQ(choose_transport(flags, true, Kind::kSharedMemory), Kind::kUdp);
  flags.faults = "drop=0.1";
  EXPECT_EQ(choose_transport(flags, false, Kind::kSharedMemory), Kind::kUdp);
  flags.transport = "shm";
  EXPECT_EQ(choose_transport(flags, false, Kind::kUdp), Kind::kSharedMemory);
  LaunchFlags links;
  links.link_netns = "v2x";
  EXPECT_EQ(choose_transport(links, false, Kind::kSharedMemory), Kind::kUdp);
  LaunchFlags secure;
  secure.security_dir = "certs";
  EXPECT_EQ(choose_transport(secure, false, Kind::kSharedMemory), Kind::kUdp);
  LaunchFlags scheduled;
  ASSERT_TRUE(parse(scheduled, {"--fault-schedule", "partition agent_1@frame=3", "--out", "o"}));
  Loader loader;
  auto plan = plan_launch(scheduled, loader.fn());
  ASSERT_TRUE(plan.is_ok()) << plan.status().message();
  EXPECT_EQ(plan->runs.front().spec.transport.kind, Kind::kUdp);
}

TEST(RunFolder, NamesParseBackAndTheIndexKeepsTheRuns) {
  for (config::RunMode mode : {config::MODE_SINGLE, config::MODE_ALL_HIT, config::MODE_ACTIVE, config::MODE_FEATURE_MAP}) {
    const RunFolder run{7, mode, std::nullopt};
    auto back = parse_run_folder_name(run_folder_name(run));
    ASSERT_TRUE(back.has_value()) << run_folder_name(run);
    EXPECT_EQ(back->cars, 7);
    EXPECT_EQ(back->mode, mode);
  }
  for (const char* bad : {"cars_active", "5cars_bogus", "x5cars_active", "5cars_", "eps_0.1"}) EXPECT_FALSE(parse_run_folder_name(bad)) << bad;
  const std::string dir = ::testing::TempDir() + "/run_index";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(add_to_run_index(dir, {3, config::MODE_ACTIVE, std::nullopt}).is_ok());
  ASSERT_TRUE(add_to_run_index(dir, {3, config::MODE_ACTIVE, 0.05}).is_ok());
  auto runs = read_run_index(dir);
  ASSERT_TRUE(runs.is_ok()) << runs.status().message();
  ASSERT_EQ(runs->size(), 2u);
  EXPECT_EQ(run_folder_name((*runs)[0]), "3cars_active");
  EXPECT_EQ(run_folder_name((*runs)[1]), "eps_0.05");
}

}  // namespace
}  // namespace actformer::launcher

// The shipped weights against random ones of the same shape, on held-out
// frames (the intersection's own seed, which the trainer never saw; its
// seeds are 101-108), over real Fast DDS through the launcher: the learned
// head keeps fewer pairs at equal or better AP. Random weights come from actformer_train_selector --epochs 0
// (the seeded initial network).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/process/child_process.h"

namespace actformer {
namespace {

nlohmann::json run_active(const std::string& name, std::vector<std::string> extra) {
  const std::string out = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {ACTFORMER_LAUNCH, "--scenario", "intersection", "--modes", "active", "--cars", "5", "--frames", "12",
                                   "--out", out, "--deadline-ms", "20000"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto launch = process::ChildProcess::spawn(args, out + ".log");
  EXPECT_TRUE(launch.is_ok());
  EXPECT_EQ(launch->wait_for(std::chrono::seconds(300)), 0) << "see " << out << ".log";
  std::ifstream in(out + "/summary.json");
  return nlohmann::json::parse(in, nullptr, false);
}

TEST(LearnedSelection, KeepsFewerPairsThanRandomWeightsAtEqualOrBetterAp) {
  const std::string random_weights = ::testing::TempDir() + "/random_selector.pb";
  auto init = process::ChildProcess::spawn({ACTFORMER_TRAIN_SELECTOR, "--epochs", "0", "--hidden", "64", "--seed", "9", "--out", random_weights},
                                           random_weights + ".log");
  ASSERT_TRUE(init.is_ok());
  ASSERT_EQ(init->wait_for(std::chrono::seconds(60)), 0) << "see " << random_weights << ".log";

  const nlohmann::json learned = run_active("learned_run", {"--domain", "73"});
  const nlohmann::json random = run_active("random_run", {"--domain", "74", "--ego-arg=--selector-weights=" + random_weights});
  ASSERT_FALSE(learned.is_discarded());
  ASSERT_FALSE(random.is_discarded());
  EXPECT_EQ(learned["frames_complete"], 12);
  EXPECT_EQ(random["frames_complete"], 12);
  const double learned_pairs = learned["n_act_per_frame"], random_pairs = random["n_act_per_frame"];
  EXPECT_LT(learned_pairs, 0.8 * random_pairs);
  EXPECT_GE(learned["ap50"].get<double>(), random["ap50"].get<double>());
  EXPECT_GE(learned["ap70"].get<double>(), random["ap70"].get<double>());
}

}  // namespace
}  // namespace actformer

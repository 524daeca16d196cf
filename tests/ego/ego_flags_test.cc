// The ego's command line and the policy behind it: the defaults EgoOptions
// and the binary share, names refused at parse time, explicit settings
// winning, and the selector checked against the feature model.

#include <gtest/gtest.h>

#include "common/selection/selector_weights.h"
#include "ego/ego_flags.h"

namespace actformer::ego {
namespace {

// Parses `args` as actformer_ego's flags; false if CLI11 refused them.
bool parse(EgoFlags& flags, std::vector<std::string> args) {
  CLI::App app;
  add_ego_flags(app, flags);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

TEST(EgoFlags, TheDefaultsAreTheLearnedHeadWithItsTrainedEpsAndThreeCameras) {
  EgoFlags flags;
  ASSERT_TRUE(parse(flags, {}));
  auto options = resolve_ego_options(flags);
  ASSERT_TRUE(options.is_ok()) << options.status().message();
  const auto shipped = selection::shipped_selector_weights();
  ASSERT_TRUE(shipped.is_ok());
  ASSERT_TRUE(shipped->has_eps());
  EXPECT_EQ(options->mode, config::MODE_ACTIVE);
  EXPECT_EQ(options->codec, msg::CODEC_FP16);
  EXPECT_EQ(options->selector.kind, config::SELECTOR_LEARNED);
  EXPECT_TRUE(options->selector.head.has_value());
  EXPECT_DOUBLE_EQ(*options->selector.eps, shipped->eps());
  EXPECT_EQ(*options->selector.max_partner_cameras_per_cell, kLearnedCamerasPerCell);
  EXPECT_EQ(options->fusion.rule, FusionRule::kEvidenceMean);
}

TEST(EgoFlags, DefaultEgoOptionsChooseWhatTheBinaryRuns) {
  const EgoOptions defaults;
  auto choice = choose_selector(defaults.selector, features::load_feature_model()->channels());
  ASSERT_TRUE(choice.is_ok()) << choice.status().message();
  EgoFlags flags;
  auto binary = resolve_ego_options(flags);
  ASSERT_TRUE(binary.is_ok());
  EXPECT_EQ(defaults.mode, binary->mode);
  EXPECT_EQ(defaults.codec, binary->codec);
  EXPECT_EQ(choice->kind, binary->selector.kind);
  EXPECT_DOUBLE_EQ(choice->eps, *binary->selector.eps);
  EXPECT_EQ(choice->max_partner_cameras_per_cell, *binary->selector.max_partner_cameras_per_cell);
  EXPECT_EQ(defaults.pose_deadline_ms, binary->pose_deadline_ms);
  EXPECT_EQ(defaults.frame_deadline_ms, binary->frame_deadline_ms);
}

TEST(EgoFlags, ThePriorTakesTwoCamerasAndTheDefaultEps) {
  EgoFlags flags;
  ASSERT_TRUE(parse(flags, {"--selector", "prior"}));
  auto options = resolve_ego_options(flags);
  ASSERT_TRUE(options.is_ok());
  EXPECT_FALSE(options->selector.head.has_value());
  EXPECT_DOUBLE_EQ(*options->selector.eps, kDefaultEps);
  EXPECT_EQ(*options->selector.max_partner_cameras_per_cell, kPriorCamerasPerCell);
}

TEST(EgoFlags, ExplicitSettingsWin) {
  EgoFlags flags;
  ASSERT_TRUE(parse(flags, {"--eps", "0.3", "--max-cameras-per-cell", "5", "--codec", "int8", "--byte-budget", "4096",
                            "--receive-budget", "675000", "--fusion", "sum", "--mode", "all_hit"}));
  auto options = resolve_ego_options(flags);
  ASSERT_TRUE(options.is_ok());
  EXPECT_DOUBLE_EQ(*options->selector.eps, 0.3);
  EXPECT_EQ(*options->selector.max_partner_cameras_per_cell, 5);
  EXPECT_EQ(options->codec, msg::CODEC_INT8);
  EXPECT_EQ(options->budget.fixed_bytes, 4096u);
  EXPECT_FALSE(options->budget.automatic);
  EXPECT_EQ(options->receive_budget_bytes, 675000u);
  EXPECT_EQ(options->fusion.rule, FusionRule::kSum);
  EXPECT_EQ(options->mode, config::MODE_ALL_HIT);
  EgoFlags automatic;
  ASSERT_TRUE(parse(automatic, {"--byte-budget", "auto"}));
  EXPECT_TRUE(resolve_ego_options(automatic)->budget.automatic);
}

TEST(EgoFlags, BadNamesAreRefusedWhenParsed) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--mode", "bogus"}, {"--selector", "greedy"}, {"--codec", "fp8"}, {"--fusion", "max"}, {"--byte-budget", "-3"},
           {"--byte-budget", "12kb"}, {"--max-cameras-per-cell", "0"}, {"--receive-budget", "0"},
           {"--receive-budget", "-5"}}) {
    EgoFlags flags;
    EXPECT_FALSE(parse(flags, args)) << args[0] << " " << args[1];
  }
}

TEST(EgoFlags, WeightsForAnotherQuerySizeAreRefusedOnce) {
  SelectorOptions selector;
  selector.head = selection::ActiveMlp::random(100, 64, 32, true, 21);
  auto choice = choose_selector(selector, 16);
  ASSERT_FALSE(choice.is_ok());
  EXPECT_NE(choice.status().message().find("100-dimensional queries, the feature model makes 16"), std::string::npos)
      << choice.status().message();
  EgoFlags flags;
  flags.weights_path = "/nonexistent/weights.pb";
  auto options = resolve_ego_options(flags);
  ASSERT_FALSE(options.is_ok());
  EXPECT_NE(options.status().message().find("--selector-weights"), std::string::npos) << options.status().message();
}

}  // namespace
}  // namespace actformer::ego

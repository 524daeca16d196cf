// A 3-car run over real Fast DDS whose agents run an ONNX backbone (a tiny
// network from agent/make_tiny_onnx.py, 32 channels) instead of the
// simulated one, and advertise its feature model. The ego, told of that
// model (--partner-model), decodes and fuses their features; told of none,
// it refuses them by reason. And a run where every vehicle, the ego too,
// runs the shipped network (--backbone net): the ego knows its model
// without being told, and fuses every partner in every frame. Given a model
// derived from the shipped one with a projection of its own (what
// actformer_fit_projection writes), the shipped network serves that
// projection: the projected codec's partners are fused, not refused for a
// payload of the wrong size.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <google/protobuf/text_format.h>

#include "actformer/config/model.pb.h"
#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

constexpr int kFrames = 6;
const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";

class OnnxRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = ::testing::TempDir();
    // The scenario's cameras are 400 x 224.
    const std::string command = std::string("/usr/bin/python3 ") + ACTFORMER_SOURCE_DIR + "/agent/make_tiny_onnx.py --out " + network() +
                                " --width 400 --height 224 --stride 8 --channels 32 > " + dir + "/onnx_run_net.log 2>&1";
    made_ = std::system(command.c_str()) == 0;
    std::ofstream(model()) << "name: \"tiny-onnx\"\nchannels: 32\nstride: 8\nembedding_seed: 11\n";
  }
  void SetUp() override { ASSERT_TRUE(made_) << "make_tiny_onnx.py failed (python3-onnx?)"; }
  static std::string network() { return ::testing::TempDir() + "/onnx_run_tiny.onnx"; }
  static std::string model() { return ::testing::TempDir() + "/onnx_run_tiny.pbtxt"; }

  // Runs active mode with ONNX agents (or, `shipped`, every vehicle on the
  // shipped network); the ego gets `ego_args`.
  static nlohmann::json run(const std::string& name, const std::string& domain, const std::vector<std::string>& ego_args,
                            bool shipped = false, const std::vector<std::string>& launch_args = {}) {
    const std::string out = ::testing::TempDir() + "/onnx_run_" + name;
    std::filesystem::remove_all(out);
    std::vector<std::string> args = {ACTFORMER_LAUNCH, "--scenario", kScenario, "--cars", "3", "--frames", std::to_string(kFrames),
                                     "--modes", "active", "--domain", domain, "--out", out};
    const std::vector<std::string> onnx_agents = {"--agent-arg=--backbone", "--agent-arg=onnx", "--agent-arg=--onnx", "--agent-arg=" + network(),
                                                  "--agent-arg=--model", "--agent-arg=" + model()};
    const std::vector<std::string> net_everywhere = {"--backbone", "net"};
    for (const std::string& a : shipped ? net_everywhere : onnx_agents) args.push_back(a);
    for (const std::string& a : ego_args) args.push_back("--ego-arg=" + a);
    args.insert(args.end(), launch_args.begin(), launch_args.end());
    auto launcher = process::ChildProcess::spawn(args, out + ".log");
    EXPECT_TRUE(launcher.is_ok());
    if (!launcher.is_ok()) return {};
    const auto code = launcher->wait_for(std::chrono::seconds(180));
    EXPECT_EQ(code, 0) << testing::tail(out + ".log", 15) << testing::tail(out + "/3cars_active/ego.log", 10);
    return nlohmann::json::parse(testing::slurp(out + "/3cars_active/ego_stats.json"), nullptr, false);
  }
  static inline bool made_ = false;
};

TEST_F(OnnxRun, TheEgoFusesPartnersOfTheModelTheyAdvertise) {
  const nlohmann::json stats = run("known", "79", {"--partner-model", model()});
  ASSERT_FALSE(stats.is_discarded());
  EXPECT_EQ(stats["partner_outcomes"].value("ok", 0), 2 * kFrames) << stats.dump();
  EXPECT_EQ(stats["partner_outcomes"].value("feature_model_mismatch", 0), 0);
  auto records = config::read_records(::testing::TempDir() + "/onnx_run_known/3cars_active/records.pb");
  ASSERT_TRUE(records.is_ok());
  ASSERT_EQ(records->size(), static_cast<std::size_t>(kFrames));
  for (const config::FrameRecord& r : *records) {
    EXPECT_GT(r.n_act_partners(), 0u) << "frame " << r.frame_id();
    for (const auto& p : r.partners()) EXPECT_EQ(p.outcome(), "ok") << "frame " << r.frame_id();
  }
}

TEST_F(OnnxRun, AnEgoThatLacksTheirModelRefusesThemByReason) {
  const nlohmann::json stats = run("unknown", "80", {});
  ASSERT_FALSE(stats.is_discarded());
  EXPECT_EQ(stats["partner_outcomes"].value("ok", 0), 0) << stats.dump();
  EXPECT_GT(stats["partner_outcomes"].value("feature_model_mismatch", 0), 0) << stats.dump();
}

TEST_F(OnnxRun, EveryVehicleRunsTheShippedNetwork) {
  const nlohmann::json stats = run("shipped", "81", {}, /*shipped=*/true);
  ASSERT_FALSE(stats.is_discarded());
  EXPECT_EQ(stats["partner_outcomes"].value("ok", 0), 2 * kFrames) << stats.dump();
  auto records = config::read_records(::testing::TempDir() + "/onnx_run_shipped/3cars_active/records.pb");
  ASSERT_TRUE(records.is_ok());
  ASSERT_EQ(records->size(), static_cast<std::size_t>(kFrames));
  for (const config::FrameRecord& r : *records) EXPECT_GT(r.n_act_partners(), 0u) << "frame " << r.frame_id();
  const std::string agent_log = testing::slurp(::testing::TempDir() + "/onnx_run_shipped/3cars_active/agent_1.log");
  EXPECT_EQ(agent_log.find("error"), std::string::npos) << agent_log;
}

TEST_F(OnnxRun, TheShippedNetworkServesTheProjectionOfTheModelItIsGiven) {
  config::FeatureModel model;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(testing::slurp(std::string(ACTFORMER_SOURCE_DIR) + "/models/backbone.pbtxt"), &model));
  constexpr int kRank = 4;
  ASSERT_NE(model.projection_rank(), kRank) << "the test needs a rank other than the shipped one";
  model.clear_projection();
  model.clear_projection_decoder();
  model.set_projection_rank(kRank);
  for (int r = 0; r < kRank; ++r) {
    for (int c = 0; c < model.channels(); ++c) model.add_projection(r == c ? 1.f : 0.f);
  }
  model.set_name("shipped_unit_rows_k4");
  std::string text;
  ASSERT_TRUE(google::protobuf::TextFormat::PrintToString(model, &text));
  const std::string path = ::testing::TempDir() + "/onnx_run_k4.pbtxt";
  std::ofstream(path) << text;
  const nlohmann::json stats = run("refitted", "86", {"--model", path}, /*shipped=*/true,
                                   {"--codec", "projected", "--agent-arg=--model", "--agent-arg=" + path});
  ASSERT_FALSE(stats.is_discarded());
  EXPECT_EQ(stats["partner_outcomes"].value("ok", 0), 2 * kFrames) << stats.dump();
}

}  // namespace
}  // namespace actformer

// The projected codec end to end over the in-process bus: with a model
// whose projection spans the simulated features (P = E^T), partners send 16
// values per point instead of 256 and the ego fuses what it fuses with exact
// fp32 features (the fused BEV within fp16 rounding); an ego asked for the
// codec without a projection refuses to start.

#include "tests/ego/ego_protocol_fixture.h"

namespace actformer::ego {
namespace {

features::FeatureModel projected_model(const features::FeatureModel& base) {
  config::FeatureModel config = base.config;
  const Eigen::MatrixXf p = base.embedding->transpose();  // 16 x C, orthonormal rows
  config.set_projection_rank(static_cast<int>(p.rows()));
  for (Eigen::Index r = 0; r < p.rows(); ++r) {
    for (Eigen::Index c = 0; c < p.cols(); ++c) config.add_projection(p(r, c));
  }
  config.set_name("simulated+span");
  return *features::make_feature_model(config, "test");
}

// Keeps the fused BEV of the last frame.
struct FusedKeeper : FrameObserver {
  void on_frame(const FrameResult& result, config::FrameRecord&) override { fused = result.fused; }
  std::vector<FusedCell> fused;
};

std::size_t response_bytes(const config::FrameRecord& record) {
  std::size_t bytes = 0;
  for (const auto& b : record.bytes()) {
    if (b.topic().rfind("FeatureResponse", 0) == 0) bytes += b.payload_bytes();
  }
  return bytes;
}

TEST_F(EgoProtocol, ProjectedCodecFusesWhatFp32FusesAtAFractionOfTheBytes) {
  const features::FeatureModel projected = projected_model(model_);
  pubsub::InProcessBus agent2_bus{"agent_2", hub_};
  std::vector<config::FrameRecord> records;
  std::vector<std::vector<FusedCell>> fused;
  std::vector<std::unique_ptr<pubsub::InProcessBus>> ego_buses;  // one each: a bus meters bytes by frame id
  for (msg::FeatureCodec codec : {msg::CODEC_FP32, msg::CODEC_PROJECTED}) {
    agents_.clear();
    ego_.reset();
    frame_ = 0;  // the same frame both times
    EgoOptions options = base_options();
    options.model = projected;
    options.codec = codec;
    auto keeper = std::make_shared<FusedKeeper>();
    options.observers.push_back(keeper);
    ego_buses.push_back(std::make_unique<pubsub::InProcessBus>("ego_0", hub_));
    ego_ = make_ego(*ego_buses.back(), options);
    ASSERT_TRUE(ego_);
    auto a1 = make_agent(agent1_bus_, 1, projected);
    auto a2 = make_agent(agent2_bus, 2, projected);
    run_frame();
    EXPECT_EQ(outcome_of(1), "ok");
    EXPECT_EQ(outcome_of(2), "ok");
    records.push_back(ego_->last_record());
    fused.push_back(keeper->fused);
  }
  ASSERT_EQ(fused[0].size(), fused[1].size());
  int covered = 0;
  for (std::size_t i = 0; i < fused[0].size(); ++i) {
    const FusedCell &a = fused[0][i], &b = fused[1][i];
    covered += a.weight > 0;
    EXPECT_NEAR(a.weight, b.weight, 1e-6) << "cell " << i;
    EXPECT_NEAR(a.total_objectness(), b.total_objectness(), 2e-3) << "cell " << i;
  }
  EXPECT_GT(covered, 100) << "too little fused to compare";
  EXPECT_LT(response_bytes(records[1]) * 10, response_bytes(records[0])) << "16 of 256 channels, 2 bytes instead of 4";
  ego_.reset();  // before its bus goes
}

TEST_F(EgoProtocol, ProjectedCodecNeedsAProjection) {
  EgoOptions options = base_options();
  options.codec = msg::CODEC_PROJECTED;
  auto ego = EgoNode::create(ego_bus_, options, ego_sensors_);
  ASSERT_FALSE(ego.is_ok());
  EXPECT_NE(ego.status().message().find("has no projection"), std::string::npos) << ego.status().message();
}

}  // namespace
}  // namespace actformer::ego

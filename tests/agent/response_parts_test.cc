// The cut of an answer (docs/WIRE.md, "Recovery within the frame"): one
// FeatureResponse per camera in the request's order, each with the header
// and its own checksum; an error is one part; a re-ask is served from the
// frame ring without capturing again, and counted.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "agent/agent_node.h"
#include "agent/response_parts.h"
#include "common/geometry/hit_set.h"
#include "common/protocol/messages_io.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "common/pubsub/payload_crc.h"
#include "tests/support/fake_vehicle.h"
#include "tests/support/wire_helpers.h"

namespace actformer::agent {
namespace {

using actformer::testing::FakeSensors;

class ResponseParts : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = *features::load_feature_model();
    sensors_ = std::make_shared<FakeSensors>(1, testing::pose_at(15, 4, 1.0), model_);
    AgentOptions options;
    options.agent_id = 1;
    auto node = AgentNode::create(agent_bus_, options, sensors_);
    ASSERT_TRUE(node.is_ok()) << node.status().message();
    node_ = std::move(node).value();
    requests_.emplace(*ego_bus_.publisher(pubsub::topics::query_request_for(1)));
    responses_.emplace(*ego_bus_.subscribe(pubsub::topics::feature_response_for(0), [this](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
      parts_[r.request_id()].push_back(r);
    }));
    node_->on_frame({frame_, 1'000'000, false});
    hub_->drain();
    // The cells each camera of the agent sees, in an ego frame 10 m behind it.
    const geometry::BevGridSpec grid = testing::grid_50();
    for (const vehicle::CameraFeatures& cam : node_->ring().find(frame_)->cameras) {
      auto projector = geometry::CameraProjector::create(cam.camera, testing::pose_at(15, 4, 1.0), testing::pose_at(5, 4, 1.0));
      std::vector<uint32_t> cells = geometry::compute_camera_hits(grid, *projector)->cells;
      if (!cells.empty()) cells_[cam.camera_id] = cells;
    }
    ASSERT_GE(cells_.size(), 3u);
  }

  msg::QueryRequest request(uint64_t id, const std::map<uint32_t, std::vector<uint32_t>>& cells, uint32_t attempt = 0, bool whole = false) {
    protocol::RequestHeader h;
    h.target_agent_id = 1;
    h.frame_id = frame_;
    h.request_id = id;
    h.world_T_ego = testing::pose_at(5, 4, 1.0);
    h.attempt = attempt;
    h.whole_maps = whole;
    return protocol::make_query_request(h, testing::grid_50(), cells);
  }

  const std::vector<msg::FeatureResponse>& ask(const msg::QueryRequest& q) {
    EXPECT_TRUE(requests_->write(q).is_ok());
    hub_->drain();
    return parts_[q.request_id()];
  }

  features::FeatureModel model_;
  std::shared_ptr<FakeSensors> sensors_;
  std::shared_ptr<pubsub::InProcessHub> hub_ = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus agent_bus_{"agent_1", hub_}, ego_bus_{"ego_0", hub_};
  std::unique_ptr<AgentNode> node_;
  std::optional<pubsub::Publisher<msg::QueryRequest>> requests_;
  std::optional<pubsub::Subscription> responses_;
  std::map<uint64_t, std::vector<msg::FeatureResponse>> parts_;
  std::map<uint32_t, std::vector<uint32_t>> cells_;
  uint64_t frame_ = 4;
};

TEST_F(ResponseParts, AnAnswerTravelsAsOnePartPerCameraInRequestOrder) {
  const auto& parts = ask(request(1, cells_));
  ASSERT_EQ(parts.size(), cells_.size());
  auto camera = cells_.begin();
  for (uint32_t k = 0; k < parts.size(); ++k, ++camera) {
    const msg::FeatureResponse& p = parts[k];
    EXPECT_EQ(p.status(), msg::RESPONSE_OK);
    EXPECT_EQ(p.part(), k);
    EXPECT_EQ(p.parts(), parts.size());
    ASSERT_EQ(p.cameras().size(), 1u);
    EXPECT_EQ(p.cameras()[0].camera_id(), camera->first) << "part " << k << " is not the request's camera " << k;
    EXPECT_EQ(p.frame_id(), frame_);
    EXPECT_GT(p.request_received_stamp_ns(), 0);
    EXPECT_GE(p.sent_stamp_ns(), p.request_received_stamp_ns());
    // Each part is a sample of its own with its own checksum: corrupting one leaves the others whole.
    std::vector<uint8_t> bytes = pubsub::type_support<msg::FeatureResponse>().serialize(&p);
    EXPECT_TRUE(pubsub::crc_matches(bytes.data(), bytes.size()));
    const msg::CameraFeatures& c = p.cameras()[0];
    // What a part costs beyond its camera's features: the header, the camera's
    // fields and sequence lengths, alignment (docs/WIRE.md quotes it).
    const std::size_t header = bytes.size() - (c.payload().size() + c.validity().size() + 4 * c.scales().size());
    EXPECT_LE(header, 136u) << "a part carries one camera";
    if (k == 0) std::printf("a part's bytes beyond its features: %zu\n", header);
  }
  EXPECT_EQ(node_->serving_by_ego().at(0).parts_written, parts.size());
}

TEST_F(ResponseParts, AReaskIsServedFromTheRingWithoutCapturingAgain) {
  ASSERT_EQ(sensors_->captures, 1);
  ASSERT_EQ(ask(request(1, cells_)).size(), cells_.size());
  const auto last = std::prev(cells_.end());
  const auto& again = ask(request(2, {{last->first, last->second}}, 1));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].part(), 0u);
  EXPECT_EQ(again[0].parts(), 1u);
  ASSERT_EQ(again[0].cameras().size(), 1u);
  EXPECT_EQ(again[0].cameras()[0].camera_id(), last->first);
  EXPECT_EQ(again[0].cameras()[0].payload(), parts_[1].back().cameras()[0].payload()) << "a repeat is the same features";
  EXPECT_EQ(sensors_->captures, 1) << "a re-ask made the agent capture again";
  const EgoServing serving = node_->serving_by_ego().at(0);
  EXPECT_EQ(serving.requests, 2u);
  EXPECT_EQ(serving.repeats, 1u);
  EXPECT_EQ(serving.repeats_served, 1u);
  EXPECT_EQ(serving.parts_written, cells_.size() + 1);
}

TEST_F(ResponseParts, WholeMapsOfEveryCameraOrOfTheListedOnes) {
  const auto& all = ask(request(1, {}, 0, true));
  ASSERT_EQ(all.size(), 6u);
  for (uint32_t k = 0; k < 6; ++k) EXPECT_EQ(all[k].cameras()[0].camera_id(), k) << "whole maps follow the frame's camera order";
  const auto& two = ask(request(2, {{1, {}}, {4, {}}}, 1, true));  // a re-ask: cameras listed without cells
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].cameras()[0].camera_id(), 1u);
  EXPECT_EQ(two[1].cameras()[0].camera_id(), 4u);
  EXPECT_EQ(two[1].cameras()[0].layout(), msg::PAYLOAD_FEATURE_MAP);
  EXPECT_EQ(two[1].cameras()[0].payload(), all[4].cameras()[0].payload());
}

TEST_F(ResponseParts, AnErrorIsOnePartWithoutCameras) {
  const auto& parts = ask(request(1, {{17, {1, 2}}}));
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].status(), msg::RESPONSE_UNKNOWN_CAMERA);
  EXPECT_EQ(parts[0].part(), 0u);
  EXPECT_EQ(parts[0].parts(), 1u);
  EXPECT_TRUE(parts[0].cameras().empty());
  msg::FeatureResponse ok;
  ok.status(msg::RESPONSE_OK);
  const auto cut = split_into_parts(ok);  // OK, but no camera: still one part
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_EQ(cut[0].parts(), 1u);
}

}  // namespace
}  // namespace actformer::agent

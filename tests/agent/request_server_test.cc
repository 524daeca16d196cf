// The agent over the in-process transport: responses equal direct sampling
// of the (embedded) feature map at projections computed independently with
// OpenCV, on both the support-pixel and the per-point path; bad requests get
// their reason codes without stalling good ones.

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "common/codec/feature_codec.h"
#include "common/geometry/hit_set.h"
#include "common/protocol/messages_io.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"
#include "tests/agent/agent_fixture.h"

namespace actformer::testing {
namespace {

cv::Matx44d to_cv(const geometry::Mat4& m) {
  cv::Matx44d out;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) out(i, j) = m(i, j);
  }
  return out;
}

struct OraclePoint {
  bool valid;
  double u, v;
};

// Pillar points of `cells` in the agent camera, by OpenCV: camera_T_ego from
// cv::Matx inverses, pixels from cv::projectPoints.
std::vector<OraclePoint> oracle_projection(const geometry::BevGridSpec& g, const std::vector<uint32_t>& cells,
                                           const geometry::PinholeCamera& cam, const geometry::Mat4& world_T_vehicle,
                                           const geometry::Mat4& world_T_ego) {
  const cv::Matx44d camera_T_ego = to_cv(cam.vehicle_T_camera).inv() * to_cv(world_T_vehicle).inv() * to_cv(world_T_ego);
  const cv::Matx33d r(camera_T_ego(0, 0), camera_T_ego(0, 1), camera_T_ego(0, 2), camera_T_ego(1, 0), camera_T_ego(1, 1),
                      camera_T_ego(1, 2), camera_T_ego(2, 0), camera_T_ego(2, 1), camera_T_ego(2, 2));
  const cv::Vec3d t(camera_T_ego(0, 3), camera_T_ego(1, 3), camera_T_ego(2, 3));
  std::vector<cv::Point3d> points;
  for (uint32_t cell : cells) {
    const double x = g.x_min + (cell % g.cols + 0.5) * (g.x_max - g.x_min) / g.cols;
    const double y = g.y_min + (cell / g.cols + 0.5) * (g.y_max - g.y_min) / g.rows;
    for (int j = 0; j < g.n_ref; ++j) points.emplace_back(x, y, g.z_min + 0.5 + (g.z_max - g.z_min - 1.0) * j / (g.n_ref - 1));
  }
  cv::Vec3d rvec;
  cv::Rodrigues(r, rvec);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(points, rvec, t, cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::noArray(), pixels);
  std::vector<OraclePoint> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Vec3d p = r * cv::Vec3d(points[i].x, points[i].y, points[i].z) + t;
    const bool valid = p[2] > 1e-5 && pixels[i].x > 0 && pixels[i].x < cam.width && pixels[i].y > 0 && pixels[i].y < cam.height;
    out.push_back({valid, pixels[i].x, pixels[i].y});
  }
  return out;
}

class RequestServing : public AgentFixture {
 protected:
  // Cells of R_hit of agent camera `camera` for the ego at its current pose.
  std::vector<uint32_t> hit_cells(const msg::AgentPose& pose, uint32_t camera) {
    const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
    auto projector = geometry::CameraProjector::create(protocol::camera_of(pose.cameras()[camera]),
                                                       protocol::from_msg(pose.world_T_vehicle()), ego_pose_);
    return compute_camera_hits(grid, *projector)->cells;
  }

  // Checks one camera of a response against the oracle; returns its layout.
  msg::PayloadLayout check_against_oracle(const msg::CameraFeatures& got, const std::vector<uint32_t>& cells) {
    const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
    const auto frame = node_->ring().find(frame_);
    const vehicle::CameraFeatures& cam = frame->cameras.at(got.camera_id());
    const auto oracle = oracle_projection(grid, cells, cam.camera, frame->world_T_vehicle, ego_pose_);
    std::vector<Eigen::Vector2d> valid_points;
    for (std::size_t i = 0; i < oracle.size(); ++i) {
      const bool bit = got.validity()[i / 8] >> (i % 8) & 1;
      EXPECT_EQ(bit, oracle[i].valid) << "pair " << i;
      if (oracle[i].valid) valid_points.emplace_back(oracle[i].u, oracle[i].v);
    }
    // Direct sampling of the embedded map: embed every pixel, then sample.
    sampling::FeatureMap embedded(cam.served_channels(), cam.map.height, cam.map.width);
    Eigen::Map<Eigen::MatrixXf>(embedded.data.data(), embedded.channels, embedded.width * embedded.height) =
        *cam.embedding * Eigen::Map<const Eigen::MatrixXf>(cam.map.data.data(), cam.map.channels, cam.map.width * cam.map.height);
    auto sampler = sampling::BilinearSampler::create(embedded.view(), cam.stride);
    const int c = cam.served_channels();
    const sampling::SupportPixels support(valid_points, {cam.map.width, cam.map.height, cam.stride});
    const std::size_t n = got.layout() == msg::PAYLOAD_POINTS ? valid_points.size() : support.pixels().size();
    auto values = codec::decode_features(got.codec(), got.payload(), got.scales(), n, c);
    EXPECT_TRUE(values.is_ok()) << values.status().message();
    std::vector<float> want(c), have(c);
    double worst = 0;
    for (std::size_t i = 0; i < valid_points.size(); ++i) {
      sampler->sample(valid_points[i].x(), valid_points[i].y(), want.data());
      if (got.layout() == msg::PAYLOAD_POINTS) {
        std::copy_n(&(*values)[i * c], c, have.begin());
      } else {
        support.sample(i, values->data(), c, have.data());
      }
      for (int k = 0; k < c; ++k) worst = std::max(worst, double(std::abs(want[k] - have[k])));
    }
    EXPECT_LT(worst, 1e-4);
    EXPECT_GT(valid_points.size(), 0u);
    return got.layout();
  }

  void SetUp() override {
    AgentFixture::SetUp();
    ego_pose_ = world_->vehicle_pose(0);
    frame_ = publish_frame();
    ASSERT_EQ(poses_.count(frame_), 1u) << "the agent published no pose";
  }

  protocol::RequestHeader header(uint64_t id) {
    protocol::RequestHeader h;
    h.ego_id = 0;
    h.target_agent_id = 1;
    h.frame_id = frame_;
    h.request_id = id;
    h.world_T_ego = ego_pose_;
    h.codec = msg::CODEC_FP32;
    return h;
  }

  geometry::Mat4 ego_pose_;
  uint64_t frame_ = 0;
};

TEST_F(RequestServing, DenseRequestTravelsAsSupportPixelsAndMatchesTheOracle) {
  const msg::AgentPose& pose = poses_.at(frame_);
  std::map<uint32_t, std::vector<uint32_t>> cells;
  for (uint32_t cam = 0; cam < pose.cameras().size(); ++cam) {
    auto hits = hit_cells(pose, cam);
    if (!hits.empty()) cells[cam] = hits;
  }
  ASSERT_GE(cells.size(), 2u) << "the partner should see part of the ego's grid";
  const msg::FeatureResponse& r = ask(protocol::make_query_request(header(1), config::bev_grid_of(scenario_), cells));
  ASSERT_EQ(r.status(), msg::RESPONSE_OK) << r.reason();
  ASSERT_EQ(r.cameras().size(), cells.size());
  int support = 0;
  for (const msg::CameraFeatures& cam : r.cameras()) {
    support += check_against_oracle(cam, cells.at(cam.camera_id())) == msg::PAYLOAD_SUPPORT_PIXELS;
  }
  EXPECT_GT(support, 0) << "small feature maps with every hit requested should use support pixels";
}

TEST_F(RequestServing, SparseRequestTravelsAsPointsAndMatchesTheOracle) {
  const msg::AgentPose& pose = poses_.at(frame_);
  int points = 0;
  for (uint32_t cam = 0; cam < pose.cameras().size(); ++cam) {
    const auto hits = hit_cells(pose, cam);
    if (hits.size() < 3) continue;
    const std::vector<uint32_t> sparse = {hits.front(), hits[hits.size() / 2], hits.back()};
    const msg::FeatureResponse& r = ask(protocol::make_query_request(header(100 + cam), config::bev_grid_of(scenario_), {{cam, sparse}}));
    ASSERT_EQ(r.status(), msg::RESPONSE_OK) << r.reason();
    points += check_against_oracle(r.cameras()[0], sparse) == msg::PAYLOAD_POINTS;
  }
  EXPECT_GT(points, 0);
}

TEST_F(RequestServing, WholeMapsCarryEveryCamera) {
  protocol::RequestHeader h = header(5);
  h.whole_maps = true;
  h.codec = msg::CODEC_INT8;
  const msg::FeatureResponse& r = ask(protocol::make_query_request(h, config::bev_grid_of(scenario_), {}));
  ASSERT_EQ(r.status(), msg::RESPONSE_OK);
  ASSERT_EQ(r.cameras().size(), 6u);
  const auto frame = node_->ring().find(frame_);
  const auto& cam = frame->cameras[0];
  EXPECT_EQ(r.cameras()[0].layout(), msg::PAYLOAD_FEATURE_MAP);
  EXPECT_EQ(r.cameras()[0].payload().size(), static_cast<std::size_t>(cam.map.width * cam.map.height * 256));
}

TEST_F(RequestServing, BadRequestsGetTheirReasonAndDoNotStallGoodOnes) {
  const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
  const std::vector<uint32_t> some = {0, 1, 2};
  const uint64_t evicted = frame_;  // announced, then pushed out of the 2-frame ring
  publish_frame();
  frame_ = publish_frame();
  struct Case {
    msg::QueryRequest request;
    msg::ResponseStatus status;
  };
  std::vector<Case> cases;
  cases.push_back({protocol::make_query_request(header(10), grid, {{42, some}}), msg::RESPONSE_UNKNOWN_CAMERA});
  msg::QueryRequest short_mask = protocol::make_query_request(header(11), grid, {{0, some}});
  auto masks = short_mask.cameras();
  masks[0].encoding(msg::MASK_BITSET);
  masks[0].data(std::vector<uint8_t>(10, 0xff));  // a 50 x 50 grid needs 313 bytes
  short_mask.cameras(masks);
  cases.push_back({short_mask, msg::RESPONSE_BAD_MASK});
  protocol::RequestHeader old = header(12);
  old.frame_id = evicted;
  cases.push_back({protocol::make_query_request(old, grid, {{0, some}}), msg::RESPONSE_FRAME_EVICTED});
  protocol::RequestHeader nan_pose = header(13);
  nan_pose.world_T_ego(1, 3) = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({protocol::make_query_request(nan_pose, grid, {{0, some}}), msg::RESPONSE_NON_FINITE_POSE});
  protocol::RequestHeader other = header(14);
  other.target_agent_id = 3;
  cases.push_back({protocol::make_query_request(other, grid, {{0, some}}), msg::RESPONSE_WRONG_TARGET});
  geometry::BevGridSpec bad_grid = grid;
  bad_grid.n_ref = 0;
  msg::QueryRequest bad_bev = protocol::make_query_request(header(15), grid, {{0, some}});
  bad_bev.bev(protocol::to_msg(bad_grid));
  cases.push_back({bad_bev, msg::RESPONSE_BAD_REQUEST});

  for (const Case& c : cases) {
    const msg::FeatureResponse& r = ask(c.request);
    EXPECT_EQ(r.status(), c.status) << r.reason();
    EXPECT_FALSE(r.reason().empty());
    EXPECT_TRUE(r.cameras().empty());
    EXPECT_EQ(node_->server().count(c.status), 1u);
  }
  // Frames never announced (a replay from before a restart, or made up) get no answer at all.
  for (uint64_t stale_frame : {frame_ + 1, frame_ + 1000}) {
    protocol::RequestHeader stale = header(30 + stale_frame - frame_);
    stale.frame_id = stale_frame;
    ASSERT_TRUE(request_pub_->write(protocol::make_query_request(stale, grid, {{0, some}})).is_ok());
    hub_->drain();
    EXPECT_EQ(responses_.count(stale.request_id), 0u) << "a stale request was answered";
  }
  EXPECT_EQ(node_->counters().stale_requests, 2u);
  const msg::FeatureResponse& good = ask(protocol::make_query_request(header(20), grid, {{0, some}}));
  EXPECT_EQ(good.status(), msg::RESPONSE_OK);
}

TEST_F(RequestServing, EvictedAfterTheRingMovesOn) {
  const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
  publish_frame();
  publish_frame();  // ring of 2: the first frame is gone
  const msg::FeatureResponse& r = ask(protocol::make_query_request(header(30), grid, {{0, {5}}}));
  EXPECT_EQ(r.status(), msg::RESPONSE_FRAME_EVICTED);
  EXPECT_NE(r.reason().find("holding 1..2"), std::string::npos) << r.reason();
}

TEST_F(RequestServing, WorldStatesFromAnotherScenarioAreIgnored) {
  msg::WorldState foreign = world_->to_message();
  foreign.scenario_digest(foreign.scenario_digest() + 1);
  ASSERT_TRUE(world_pub_->write(foreign).is_ok());
  hub_->drain();
  EXPECT_EQ(feed_->rejected(), 1u);
  msg::WorldState broken = world_->to_message();
  auto actors = broken.actors();
  actors[3].yaw(std::numeric_limits<double>::infinity());
  broken.actors(actors);
  ASSERT_TRUE(world_pub_->write(broken).is_ok());
  hub_->drain();
  EXPECT_EQ(feed_->rejected(), 2u);
  EXPECT_EQ(node_->counters().frames.load(), 1u);
}

}  // namespace
}  // namespace actformer::testing

namespace actformer::testing {
namespace {

TEST_F(RequestServing, OneAgentServesSeveralEgos) {
  pubsub::InProcessBus ego1_bus{"ego_1", hub_};
  std::vector<uint64_t> ego1_ids;
  auto sub = ego1_bus.subscribe(pubsub::topics::feature_response_for(1), [&](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
    ego1_ids.push_back(r.request_id());
  });
  auto ego1_requests = ego1_bus.publisher(pubsub::topics::query_request_for(1));
  ASSERT_TRUE(sub.is_ok() && ego1_requests.is_ok());
  const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
  protocol::RequestHeader h = header(41);
  h.ego_id = 1;
  ASSERT_TRUE(ego1_requests->write(protocol::make_query_request(h, grid, {{0, {1, 2, 3}}})).is_ok());
  const msg::FeatureResponse& r0 = ask(protocol::make_query_request(header(42), grid, {{0, {1, 2, 3}}}));
  EXPECT_EQ(r0.status(), msg::RESPONSE_OK);
  EXPECT_EQ(ego1_ids, (std::vector<uint64_t>{41})) << "ego 1 gets its own response on its own topic";
  EXPECT_EQ(responses_.count(41), 0u) << "ego 0 does not see ego 1's response";
}

}  // namespace
}  // namespace actformer::testing

namespace actformer::testing {
namespace {

TEST_F(RequestServing, RequestsThatWouldCostTooMuchAreRefusedBeforeAnyWork) {
  // Once: a 6-byte run-length "all set" mask on a 4096 x 4096 grid with 8
  // reference points made the agent project 134M points (> 1 GB) per camera.
  geometry::BevGridSpec huge = config::bev_grid_of(scenario_);
  huge.rows = huge.cols = 4096;
  huge.n_ref = 8;
  msg::QueryRequest request = protocol::make_query_request(header(40), huge, {});
  std::vector<msg::CameraMask> masks;
  for (uint32_t cam = 0; cam < 6; ++cam) {
    msg::CameraMask mask;
    mask.camera_id(cam);
    mask.encoding(msg::MASK_RUN_LENGTH);
    mask.data({0x00, 0x80, 0x80, 0x80, 0x08});  // unset 0, set 2^24 = every cell
    masks.push_back(mask);
  }
  request.cameras(masks);
  const msg::FeatureResponse& r = ask(request);
  EXPECT_EQ(r.status(), msg::RESPONSE_OVER_LIMIT);
  EXPECT_NE(r.reason().find("cells"), std::string::npos) << r.reason();
  EXPECT_EQ(node_->server().count(msg::RESPONSE_OVER_LIMIT), 1u);
  // A good request right after is still served.
  EXPECT_EQ(ask(protocol::make_query_request(header(41), config::bev_grid_of(scenario_), {{0, {5}}})).status(), msg::RESPONSE_OK);
}

}  // namespace
}  // namespace actformer::testing

namespace actformer::testing {
namespace {

TEST_F(RequestServing, ProjectedCodecWithoutAProjectionIsRefusedByReason) {
  const geometry::BevGridSpec grid = config::bev_grid_of(scenario_);
  protocol::RequestHeader h = header(40);
  h.codec = msg::CODEC_PROJECTED;
  const msg::FeatureResponse& r = ask(protocol::make_query_request(h, grid, {{0, {0, 1, 2}}}));
  EXPECT_EQ(r.status(), msg::RESPONSE_BAD_REQUEST);
  EXPECT_NE(r.reason().find("no projection"), std::string::npos) << r.reason();
}

}  // namespace
}  // namespace actformer::testing

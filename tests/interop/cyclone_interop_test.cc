// Interop with a second DDS vendor. A 3-car run over UDP (Fast DDS) is
// joined by actformer_cyclone_peer, a Cyclone DDS program with its own
// idlc-generated types. It reads AgentPose and Detections, poses as ego 7,
// sends agent 1 a QueryRequest and decodes the FeatureResponse. This test
// hears the same response over Fast DDS and checks, against the project's
// own code: every pose of agent 1 both vendors heard is the same; the
// agent understood Cyclone's request (status OK, validity equal to the
// project's projection of the requested cells); Cyclone's decoded features
// equal the project's decoding of the same sample, value for value.

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "common/codec/feature_codec.h"
#include "common/geometry/hit_set.h"
#include "common/process/child_process.h"
#include "common/protocol/messages_io.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "common/sampling/pillar_samples.h"
#include "tests/support/inbox.h"
#include "tests/support/wire_helpers.h"

namespace actformer {
namespace {

constexpr int kDomain = 43;
constexpr uint32_t kForeignEgo = 7;

struct PeerReport {
  uint64_t detections = 0;
  uint64_t pose_frame = 0;
  geometry::Mat4 pose_world_T_vehicle;
  uint64_t request_id = 0, request_frame = 0;
  geometry::Mat4 world_T_ego;
  int status = -1;
  uint32_t cameras = 0;
  uint32_t camera_id = 0;
  int codec = -1, layout = -1;
  std::vector<uint8_t> validity;
  std::vector<float> values;
  std::map<uint64_t, geometry::Mat4> seen_poses;  // frame -> agent 1's pose, as Cyclone read it
};

geometry::Mat4 read_mat(std::istream& in) {
  geometry::Mat4 m;
  for (int i = 0; i < 16; ++i) in >> m(i / 4, i % 4);
  return m;
}

PeerReport read_report(const std::string& path) {
  PeerReport r;
  std::ifstream file(path);
  for (std::string line; std::getline(file, line);) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "detections") {
      in >> r.detections;
    } else if (tag == "pose") {
      uint32_t agent;
      in >> agent >> r.pose_frame;
      r.pose_world_T_vehicle = read_mat(in);
      r.seen_poses[r.pose_frame] = r.pose_world_T_vehicle;
    } else if (tag == "request") {
      uint32_t ego;
      in >> r.request_id >> r.request_frame >> ego;
      r.world_T_ego = read_mat(in);
    } else if (tag == "response") {
      uint64_t id, frame;
      in >> id >> r.status >> frame >> r.cameras;
    } else if (tag == "camera") {
      std::size_t bytes;
      std::string hex;
      in >> r.camera_id >> r.codec >> r.layout >> bytes >> hex;
      for (std::size_t i = 0; i + 1 < hex.size(); i += 2) r.validity.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    } else if (tag == "values") {
      std::size_t n;
      in >> n;
      r.values.resize(n);
      for (float& v : r.values) in >> v;
    } else if (tag == "seen") {
      uint64_t frame;
      in >> frame;
      r.seen_poses[frame] = read_mat(in);
    }
  }
  return r;
}

// The request the peer builds (interop/cyclone_peer.c): a 50 x 50 grid over
// +-51.2 m (testing::grid_50), camera 0, rows 22..27 x columns 27..39.

std::vector<uint32_t> peer_cells() {
  std::vector<uint32_t> cells;
  for (uint32_t h = 22; h < 28; ++h) {
    for (uint32_t w = 27; w < 40; ++w) cells.push_back(h * 50 + w);
  }
  return cells;
}

TEST(CycloneInterop, ForeignEgoReadsPosesAndDetectionsAndGetsFeatures) {
  pubsub::TransportConfig transport;
  transport.kind = pubsub::TransportConfig::Kind::kUdp;
  transport.domain_id = kDomain;
  transport.interfaces = {"127.0.0.1"};
  auto bus = pubsub::DdsBus::create("interop_check", transport);
  ASSERT_TRUE(bus.is_ok()) << bus.status().message();
  testing::Inbox<msg::FeatureResponse> responses;
  testing::Inbox<msg::AgentPose> poses;
  auto response_sub = (*bus)->subscribe(pubsub::topics::feature_response_for(kForeignEgo),
                                        [&](const msg::FeatureResponse& r, const pubsub::SampleInfo&) { responses.put(r.request_id(), r); });
  auto pose_sub = (*bus)->subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) {
    if (p.agent_id() == 1) poses.put(p.frame_id(), p);
  });
  ASSERT_TRUE(response_sub.is_ok() && pose_sub.is_ok());

  const std::string dir = ::testing::TempDir() + "/interop";
  setenv("ACTFORMER_INTERFACES", "127.0.0.1", 1);  // advertise loopback, as the shipped Cyclone config listens there
  auto run = process::ChildProcess::spawn({ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt",
                                           "--cars", "3", "--frames", "100000", "--modes", "active", "--transport", "udp",
                                           "--domain", std::to_string(kDomain), "--out", dir},
                                          ::testing::TempDir() + "/interop_launch.log");
  unsetenv("ACTFORMER_INTERFACES");
  ASSERT_TRUE(run.is_ok());
  // Cyclone keeps the poses it hears before its answer, a few frames. Start it
  // once Fast DDS hears agent 1 too, so both readers hear those frames: under
  // load, UDP discovery of this reader can otherwise end after them.
  ASSERT_TRUE(poses.wait_any(std::chrono::seconds(60))) << "Fast DDS heard no pose of agent 1; see " << ::testing::TempDir() << "/interop_launch.log";
  setenv("CYCLONEDDS_URI", (std::string("file://") + ACTFORMER_SOURCE_DIR + "/interop/cyclonedds.xml").c_str(), 1);
  const std::string report_path = ::testing::TempDir() + "/cyclone_peer.txt";
  std::remove(report_path.c_str());
  auto peer = process::ChildProcess::spawn({ACTFORMER_CYCLONE_PEER, "--domain", std::to_string(kDomain), "--agent", "1", "--ego",
                                            std::to_string(kForeignEgo), "--out", report_path, "--timeout", "90"},
                                           ::testing::TempDir() + "/cyclone_peer.log");
  ASSERT_TRUE(peer.is_ok());
  const std::optional<int> peer_exit = peer->wait_for(std::chrono::seconds(120));
  const PeerReport report = read_report(report_path);
  // The agent opens its writer to ego 7 on Cyclone's first request, so this
  // reader may match it only after Cyclone has its answer: wait for the same
  // sample (transient-local) while the agent still runs, then stop the run.
  const bool answered = peer_exit == 0;
  auto response = responses.wait_for(report.request_id, std::chrono::seconds(answered ? 20 : 0));
  run->signal(SIGINT);  // the launcher stops its children
  EXPECT_EQ(run->wait_for(std::chrono::seconds(30)), 130);
  ASSERT_EQ(peer_exit, 0) << "see " << ::testing::TempDir() << "/cyclone_peer.log";

  EXPECT_GT(report.detections, 0u) << "Cyclone read no Detections";
  // Every pose both heard is the same. Either reader may skip a pose (agent
  // 1's writer keeps only its last), so they are compared where both have one.
  std::optional<msg::AgentPose> pose;  // a pose Fast DDS delivered, for the cameras (fixed on the car)
  int both_heard = 0;
  for (const auto& [frame, world_T_vehicle] : report.seen_poses) {
    auto delivered = poses.wait_for(frame, std::chrono::seconds(0));
    if (!delivered) continue;
    ++both_heard;
    EXPECT_EQ(world_T_vehicle, protocol::from_msg(delivered->world_T_vehicle())) << "frame " << frame;
    pose = delivered;
  }
  ASSERT_GT(both_heard, 0) << "Fast DDS heard none of the " << report.seen_poses.size() << " poses Cyclone kept";
  // The agent answered Cyclone's request; Fast DDS heard the same sample.
  ASSERT_TRUE(response.has_value()) << "Fast DDS never saw the response to Cyclone's request";
  ASSERT_EQ(report.status, msg::RESPONSE_OK);
  ASSERT_EQ(response->cameras().size(), 1u);
  const msg::CameraFeatures& cam = response->cameras()[0];
  EXPECT_EQ(report.camera_id, cam.camera_id());
  EXPECT_EQ(report.codec, static_cast<int>(msg::CODEC_FP32));
  EXPECT_EQ(report.layout, static_cast<int>(cam.layout()));
  EXPECT_EQ(report.validity, cam.validity());
  // The project's own geometry gives the same validity for Cyclone's request.
  const msg::CameraInfo& info = pose->cameras()[0];
  auto projector = geometry::CameraProjector::create(protocol::camera_of(info), report.pose_world_T_vehicle, report.world_T_ego);
  ASSERT_TRUE(projector.is_ok());
  const sampling::PillarSamples expected = sampling::project_pillars(testing::grid_50(), *projector, peer_cells());
  EXPECT_EQ(report.validity, expected.validity);
  ASSERT_GT(expected.points.size(), 0u) << "the request should hit the front camera";
  // Cyclone's decoded values equal the project's decoding of the same sample.
  const sampling::SupportPixels support(expected.points,
                                        sampling::feature_grid_for(static_cast<int>(info.width()), static_cast<int>(info.height()),
                                                                   static_cast<int>(info.feature_stride())));
  const std::size_t n = cam.layout() == msg::PAYLOAD_POINTS ? expected.points.size() : support.pixels().size();
  auto decoded = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), n, static_cast<int>(info.feature_dim()));
  ASSERT_TRUE(decoded.is_ok()) << decoded.status().message();
  ASSERT_EQ(report.values.size(), decoded->size());
  EXPECT_EQ(report.values, *decoded);
}

}  // namespace
}  // namespace actformer

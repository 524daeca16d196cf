// The whole system on a recorded dataset, over real Fast DDS: the simulator
// exports a 5-car scene (lossless images) as V2X-Sim and as OPV2V, and
// actformer_launch --dataset replays each through the world, the ego and
// the agents with the shipped network. Every frame's detections, selection
// counts and request/response bytes equal the live run's on the same
// scenario with the same backbone, but for the float rounding of poses
// read back from the files. Three four-camera OPV2V cars, all egos, fuse
// each other. And what a recorded scene fixes is refused by the launcher,
// naming the flag.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

constexpr int kFrames = 3;
const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";

std::string dir_of(const std::string& name) { return ::testing::TempDir() + "/dataset_replay_" + name; }

int run_tool(const std::vector<std::string>& args, const std::string& log, int timeout_s = 240) {
  auto child = process::ChildProcess::spawn(args, log);
  if (!child.is_ok()) return -1;
  return child->wait_for(std::chrono::seconds(timeout_s)).value_or(-1);
}

// Runs active mode on 5 cars with the shipped network: `source` is
// {"--scenario", file} or the dataset flags. The records of the run.
std::vector<config::FrameRecord> launch(const std::string& name, const std::string& domain, const std::vector<std::string>& source) {
  const std::string out = dir_of(name);
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {ACTFORMER_LAUNCH, "--modes", "active", "--frames", std::to_string(kFrames), "--backbone", "net",
                                   "--domain", domain, "--out", out};
  args.insert(args.end(), source.begin(), source.end());
  const int code = run_tool(args, out + ".log");
  EXPECT_EQ(code, 0) << testing::tail(out + ".log", 15) << testing::tail(out + "/5cars_active/world.log", 10);
  auto records = config::read_records(out + "/5cars_active/records.pb");
  EXPECT_TRUE(records.is_ok()) << records.status().message();
  return records.is_ok() ? *records : std::vector<config::FrameRecord>{};
}

uint64_t protocol_bytes(const config::FrameRecord& r) {
  uint64_t bytes = 0;
  for (const config::TopicBytes& t : r.bytes()) {
    if (t.topic().rfind("FeatureResponse", 0) == 0 || t.topic().rfind("QueryRequest", 0) == 0) bytes += t.payload_bytes();
  }
  return bytes;
}

// Ground-truth cars and trucks (OPV2V records vehicles only, and as one class).
int vehicles_in(const config::FrameRecord& r) {
  int n = 0;
  for (const config::Box& b : r.ground_truth()) n += b.object_class() <= 1 ? 1 : 0;
  return n;
}

// Detections equal but for the float rounding of poses read back from the
// files (V2X-Sim's quaternions, OPV2V's degrees): the same boxes in the
// same order, every coordinate within kTolerance.
constexpr double kTolerance = 1e-4;
double box_difference(const config::Box& a, const config::Box& b) {
  double d = std::abs(a.score() - b.score());
  for (auto [p, q] : {std::pair{a.x(), b.x()}, {a.y(), b.y()}, {a.z(), b.z()}, {a.length(), b.length()}, {a.width(), b.width()},
                      {a.height(), b.height()}, {a.yaw(), b.yaw()}}) {
    d = std::max(d, static_cast<double>(std::abs(p - q)));
  }
  return d;
}

void expect_same_frames(const std::vector<config::FrameRecord>& live, const std::vector<config::FrameRecord>& replayed) {
  ASSERT_EQ(live.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(replayed.size(), live.size());
  double worst = 0;
  for (std::size_t f = 0; f < live.size(); ++f) {
    const config::FrameRecord& a = live[f];
    const config::FrameRecord& b = replayed[f];
    EXPECT_EQ(a.frame_id(), b.frame_id());
    EXPECT_EQ(a.n_ori(), b.n_ori()) << "frame " << f;
    EXPECT_EQ(a.n_act(), b.n_act()) << "frame " << f;
    EXPECT_EQ(a.n_act_partners(), b.n_act_partners()) << "frame " << f;
    EXPECT_EQ(protocol_bytes(a), protocol_bytes(b)) << "frame " << f;
    EXPECT_GT(protocol_bytes(a), 0u) << "frame " << f;
    ASSERT_EQ(a.detections_size(), b.detections_size()) << "frame " << f;
    for (int i = 0; i < a.detections_size(); ++i) {
      EXPECT_EQ(a.detections(i).object_class(), b.detections(i).object_class()) << "frame " << f << " detection " << i;
      const double d = box_difference(a.detections(i), b.detections(i));
      worst = std::max(worst, d);
      EXPECT_LE(d, kTolerance) << "frame " << f << " detection " << i << ": " << a.detections(i).ShortDebugString() << " vs "
                               << b.detections(i).ShortDebugString();
    }
    for (const auto& p : b.partners()) EXPECT_EQ(p.outcome(), "ok") << "frame " << f << " partner " << p.agent_id();
    EXPECT_EQ(vehicles_in(a), vehicles_in(b)) << "frame " << f;
  }
  std::printf("largest difference of a detection's coordinates or score: %.3g\n", worst);
}

class DatasetReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    exported_ = true;
    for (const char* format : {"v2x-sim", "opv2v"}) {
      const std::string out = dir_of(std::string("export_") + format);
      std::filesystem::remove_all(out);
      exported_ &= run_tool({ACTFORMER_EXPORT, "--format", format, "--scenario", kScenario, "--frames", std::to_string(kFrames), "--out", out, "--png"},
                            out + ".log") == 0;
    }
    live_ = launch("live", "94", {"--scenario", kScenario});
  }
  void SetUp() override { ASSERT_TRUE(exported_) << testing::tail(dir_of("export_v2x-sim.log"), 10) << testing::tail(dir_of("export_opv2v.log"), 10); }

  static inline bool exported_ = false;
  static inline std::vector<config::FrameRecord> live_;
};

TEST_F(DatasetReplay, V2xSimReplayEqualsTheLiveRun) {
  expect_same_frames(live_, launch("v2x_sim", "95", {"--dataset", dir_of("export_v2x-sim"), "--format", "v2x-sim"}));
}

TEST_F(DatasetReplay, Opv2vReplayEqualsTheLiveRun) {
  expect_same_frames(live_, launch("opv2v", "96", {"--dataset", dir_of("export_opv2v"), "--format", "opv2v"}));
}

// Three OPV2V cars with four cameras each, every vehicle an ego: each ego's
// rig is what its recorded frames hold, and each fuses both partners in
// every frame.
TEST_F(DatasetReplay, FourCameraCarsAllEgos) {
  const std::string scenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/four_cameras_three_cars.pbtxt";
  const std::string data = dir_of("export_four_cameras"), out = dir_of("four_cameras");
  std::filesystem::remove_all(data);
  std::filesystem::remove_all(out);
  ASSERT_EQ(run_tool({ACTFORMER_EXPORT, "--format", "opv2v", "--scenario", scenario, "--frames", std::to_string(kFrames), "--out", data}, data + ".log"), 0)
      << testing::tail(data + ".log", 10);
  const int code = run_tool({ACTFORMER_LAUNCH, "--dataset", data, "--format", "opv2v", "--modes", "active", "--egos", "all", "--backbone", "net",
                             "--domain", "97", "--out", out},
                            out + ".log");
  ASSERT_EQ(code, 0) << testing::tail(out + ".log", 15);
  for (const std::string ego : {"", "/ego_1", "/ego_2"}) {
    auto records = config::read_records(out + "/3cars_active" + ego + "/records.pb");
    ASSERT_TRUE(records.is_ok()) << ego << ": " << records.status().message();
    ASSERT_EQ(records->size(), static_cast<std::size_t>(kFrames)) << ego;
    for (const config::FrameRecord& r : *records) {
      ASSERT_EQ(r.partners_size(), 2) << ego << " frame " << r.frame_id();
      for (const auto& p : r.partners()) EXPECT_EQ(p.outcome(), "ok") << ego << " frame " << r.frame_id() << " partner " << p.agent_id();
      EXPECT_GT(r.n_act_partners(), 0u) << ego << " frame " << r.frame_id();
    }
  }
  const std::string log = testing::slurp(out + "/3cars_active/vehicle_0.log");
  EXPECT_NE(log.find("opv2v scene"), std::string::npos) << log.substr(0, 2000);
}

TEST_F(DatasetReplay, TheLauncherRefusesWhatTheSceneFixes) {
  const std::vector<std::string> dataset = {ACTFORMER_LAUNCH, "--dataset", dir_of("export_v2x-sim"), "--format", "v2x-sim", "--out", dir_of("refused")};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--backbone", "sim"}, "--dataset needs an image backbone"},
      {{"--backbone", "net", "--image-size", "200"}, "--image-size does not apply"},
      {{"--backbone", "net", "--cars", "3"}, "the scene has 5 vehicles"},
      {{"--backbone", "net", "--scene", "scene_99"}, "scene_99"},
  };
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = dataset;
    args.insert(args.end(), extra.begin(), extra.end());
    const std::string log = dir_of("refused.log");
    EXPECT_EQ(run_tool(args, log, 60), 2) << extra.back();
    EXPECT_NE(testing::slurp(log).find(message), std::string::npos) << testing::slurp(log);
  }
}

}  // namespace
}  // namespace actformer

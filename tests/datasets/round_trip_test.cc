// The round trip at the sensor seam: actformer_export writes a five-car
// scene of the simulator in each format (lossless images), and the readers
// (V2xSimSource, Opv2vSource) give back, for every vehicle and frame, the
// simulator's own camera frame: bit-identical images, and the pose, the
// intrinsics and the mounts to 1e-9; and the ground truth as annotations.

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "datasets/export/scenario_export.h"
#include "datasets/opv2v_dataset.h"
#include "datasets/recorded_camera_source.h"
#include "common/vehicle/backbone_sensor_source.h"
#include "common/vehicle/shipped_network.h"
#include "datasets/v2x_sim_dataset.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "tests/datasets/handmade_dataset.h"

namespace actformer::datasets {
namespace {

constexpr int kFrames = 2;
constexpr double kTolerance = 1e-9;

int run_export(const std::string& arguments) {
  return std::system((std::string(ACTFORMER_EXPORT) + " " + arguments + " > /dev/null 2>&1").c_str());
}

// The simulator's camera frames of every connected vehicle, frame by frame, as the vehicles grab them.
struct SimulatorFrames {
  config::Scenario scenario;
  std::vector<std::vector<vehicle::CameraFrame>> frames;  // [frame][vehicle]
  std::vector<std::vector<sim::ActorBox>> actors;         // [frame]
};

SimulatorFrames simulate(const std::string& name, int frames) {
  SimulatorFrames out;
  out.scenario = *sim::load_scenario(name);
  sim::World world = *sim::World::create(out.scenario);
  auto history = std::make_shared<sim::WorldHistory>(4);
  for (int f = 0; f < frames; ++f) {
    if (f > 0) world.step();
    auto frame = std::make_shared<sim::WorldFrame>();
    frame->frame_id = world.frame_id();
    frame->actors = world.actors();
    history->push(frame);
    out.actors.push_back(frame->actors);
    out.frames.emplace_back();
    for (int k = 0; k < out.scenario.connected().count(); ++k) {
      sim::SimulatedCameras cameras(out.scenario, static_cast<uint32_t>(k), history);
      out.frames.back().push_back(*cameras.grab({frame->frame_id, 0, false, 0}));
    }
  }
  return out;
}

double max_difference(const geometry::Mat4& a, const geometry::Mat4& b) { return (a - b).cwiseAbs().maxCoeff(); }

void expect_same_frame(const vehicle::CameraFrame& sim, const vehicle::CameraFrame& read, const std::string& what) {
  EXPECT_LT(max_difference(sim.world_T_vehicle, read.world_T_vehicle), kTolerance) << what;
  ASSERT_EQ(sim.cameras.size(), read.cameras.size()) << what;
  for (std::size_t i = 0; i < sim.cameras.size(); ++i) {
    const geometry::PinholeCamera &a = sim.cameras[i].camera, &b = read.cameras[i].camera;
    const std::string cam = what + " camera " + std::to_string(i);
    EXPECT_EQ(a.width, b.width) << cam;
    EXPECT_EQ(a.height, b.height) << cam;
    EXPECT_NEAR(a.fx, b.fx, kTolerance) << cam;
    EXPECT_NEAR(a.fy, b.fy, kTolerance) << cam;
    EXPECT_NEAR(a.cx, b.cx, kTolerance) << cam;
    EXPECT_NEAR(a.cy, b.cy, kTolerance) << cam;
    EXPECT_LT(max_difference(a.vehicle_T_camera, b.vehicle_T_camera), kTolerance) << cam;
    ASSERT_EQ(sim.cameras[i].bgr.size(), read.cameras[i].bgr.size()) << cam;
    ASSERT_EQ(sim.cameras[i].bgr.type(), read.cameras[i].bgr.type()) << cam;
    EXPECT_EQ(cv::norm(sim.cameras[i].bgr, read.cameras[i].bgr, cv::NORM_INF), 0.0) << cam << ": images differ";
  }
}

double angle_difference(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

void expect_box(const sim::ActorBox& actor, const RecordedBox& box, bool same_class) {
  const std::string what = "actor " + std::to_string(actor.id);
  if (same_class) {
    EXPECT_EQ(static_cast<int>(box.object_class), static_cast<int>(actor.actor_class)) << what;
  }
  EXPECT_LT((box.center - actor.center).cwiseAbs().maxCoeff(), kTolerance) << what;
  EXPECT_LT((box.size - actor.size).cwiseAbs().maxCoeff(), kTolerance) << what;
  EXPECT_LT(angle_difference(box.yaw, actor.yaw), kTolerance) << what;
}

TEST(DatasetRoundTrip, V2xSimExportReadsBackAsTheSimulatorsCameraFrames) {
  const testing::TestFolder scratch("v2x_round_trip");
  const std::string root = scratch.path();
  ASSERT_EQ(run_export("--format v2x-sim --scenario intersection --frames " + std::to_string(kFrames) + " --out " + root + " --png --scene-number 7"), 0);
  const SimulatorFrames sim = simulate("intersection", kFrames);
  const int cars = sim.scenario.connected().count();
  ASSERT_EQ(cars, 5);
  for (int k = 0; k < cars; ++k) {
    auto source = V2xSimSource::open(root, "v2.0-mini", "scene_7", static_cast<uint32_t>(k + 1));
    ASSERT_TRUE(source.is_ok()) << source.status().message();
    EXPECT_EQ((*source)->scene().frame_count, static_cast<std::size_t>(kFrames));
    for (int f = 0; f < kFrames; ++f) {
      auto frame = (*source)->grab({static_cast<uint64_t>(f), 0, false, 0});
      ASSERT_TRUE(frame.is_ok()) << frame.status().message();
      expect_same_frame(sim.frames[f][k], *frame, "agent " + std::to_string(k + 1) + " frame " + std::to_string(f));
      for (std::size_t i = 0; i < frame->cameras.size(); ++i) EXPECT_EQ(frame->cameras[i].name, sim.frames[f][k].cameras[i].name);
    }
  }
  auto dataset = V2xSimDataset::open(root, "v2.0-mini");
  ASSERT_TRUE(dataset.is_ok());
  EXPECT_EQ((*dataset)->scenes().at(0).agents, (std::vector<uint32_t>{1, 2, 3, 4, 5}));
  for (int f = 0; f < kFrames; ++f) {
    auto boxes = (*dataset)->annotations(0, static_cast<std::size_t>(f));
    ASSERT_TRUE(boxes.is_ok());
    ASSERT_EQ(boxes->size(), sim.actors[f].size());
    for (std::size_t i = 0; i < boxes->size(); ++i) expect_box(sim.actors[f][i], (*boxes)[i], true);
  }
}

TEST(DatasetRoundTrip, V2xSimJpegExportIsCloseToTheRender) {
  const testing::TestFolder scratch("v2x_jpeg");
  const std::string root = scratch.path();
  ASSERT_EQ(run_export("--format v2x-sim --scenario intersection --frames 1 --out " + root), 0);
  const SimulatorFrames sim = simulate("intersection", 1);
  auto source = V2xSimSource::open(root, "v2.0-mini", "scene_1", 2);
  ASSERT_TRUE(source.is_ok()) << source.status().message();
  auto frame = (*source)->grab({0, 0, false, 0});
  ASSERT_TRUE(frame.is_ok()) << frame.status().message();
  ASSERT_EQ(frame->cameras.size(), sim.frames[0][1].cameras.size());
  for (std::size_t i = 0; i < frame->cameras.size(); ++i) {
    const double mean_error = cv::norm(frame->cameras[i].bgr, sim.frames[0][1].cameras[i].bgr, cv::NORM_L1) / frame->cameras[i].bgr.total() / 3;
    EXPECT_LT(mean_error, 4.0) << "camera " << i;
  }
}

TEST(DatasetRoundTrip, Opv2vExportReadsBackAsTheSimulatorsCameraFrames) {
  const testing::TestFolder scratch("opv2v_round_trip");
  const std::string root = scratch.path();
  ASSERT_EQ(run_export("--format opv2v --scenario intersection --frames " + std::to_string(kFrames) + " --out " + root), 0);
  const SimulatorFrames sim = simulate("intersection", kFrames);
  const int cars = sim.scenario.connected().count();
  for (int k = 0; k < cars; ++k) {
    auto source = Opv2vSource::open(root, "test", "2026_01_01_00_00_00", static_cast<uint32_t>(k));
    ASSERT_TRUE(source.is_ok()) << source.status().message();
    EXPECT_EQ((*source)->scene().file_indices, (std::vector<uint64_t>{0, 2}));  // OPV2V's index steps by 2
    for (int f = 0; f < kFrames; ++f) {
      auto frame = (*source)->grab({static_cast<uint64_t>(f), 0, false, 0});
      ASSERT_TRUE(frame.is_ok()) << frame.status().message();
      expect_same_frame(sim.frames[f][k], *frame, "cav " + std::to_string(k) + " frame " + std::to_string(f));
    }
  }
  auto dataset = Opv2vDataset::open(root, "test");
  ASSERT_TRUE(dataset.is_ok());
  for (int f = 0; f < kFrames; ++f) {
    auto boxes = (*dataset)->annotations(0, static_cast<std::size_t>(f));
    ASSERT_TRUE(boxes.is_ok());
    std::size_t vehicles = 0;
    for (const sim::ActorBox& actor : sim.actors[f]) {
      if (actor.actor_class != sim::ActorClass::kCar && actor.actor_class != sim::ActorClass::kTruck) continue;
      ++vehicles;
      const auto it = std::find_if(boxes->begin(), boxes->end(), [&](const RecordedBox& b) { return b.instance == std::to_string(actor.id); });
      ASSERT_NE(it, boxes->end()) << "vehicle " << actor.id << " is not annotated";
      expect_box(actor, *it, false);
    }
    EXPECT_EQ(boxes->size(), vehicles);  // OPV2V annotates vehicles only
  }
}

TEST(DatasetRoundTrip, ShippedNetworkGivesTheReplayTheLiveFeatures) {
  // The same backbone on the replayed frame and on the live render: the same feature bytes.
  const testing::TestFolder scratch("v2x_features");
  const std::string root = scratch.path();
  ASSERT_EQ(run_export("--format v2x-sim --scenario intersection --frames 1 --out " + root + " --png"), 0);
  const config::Scenario scenario = *sim::load_scenario("intersection");
  sim::World world = *sim::World::create(scenario);
  auto history = std::make_shared<sim::WorldHistory>(4);
  auto frame = std::make_shared<sim::WorldFrame>();
  frame->actors = world.actors();
  history->push(frame);
  auto replay = V2xSimSource::open(root, "v2.0-mini", "scene_1", 3);
  ASSERT_TRUE(replay.is_ok()) << replay.status().message();
  auto live_net = vehicle::shipped_network(), replay_net = vehicle::shipped_network();
  ASSERT_TRUE(live_net.is_ok() && replay_net.is_ok());
  vehicle::BackboneSensorSource live(std::make_unique<sim::SimulatedCameras>(scenario, 2, history), std::move(live_net).value());
  vehicle::BackboneSensorSource replayed(std::move(replay).value(), std::move(replay_net).value());
  auto a = live.capture({0, 0, false, 0});
  auto b = replayed.capture({0, 0, false, 0});
  ASSERT_TRUE(a.is_ok()) << a.status().message();
  ASSERT_TRUE(b.is_ok()) << b.status().message();
  ASSERT_EQ(a->cameras.size(), b->cameras.size());
  for (std::size_t i = 0; i < a->cameras.size(); ++i) {
    const sampling::FeatureMap &x = a->cameras[i].map, &y = b->cameras[i].map;
    ASSERT_EQ(x.channels, y.channels);
    ASSERT_EQ(x.height, y.height);
    ASSERT_EQ(x.width, y.width);
    EXPECT_TRUE(x.data == y.data) << "camera " << i << ": the feature maps differ";
  }
}

TEST(DatasetRoundTrip, ExportRefusesUnknownFormatsByName) {
  const testing::TestFolder scratch("export_refusals");
  const std::string root = scratch.path();
  EXPECT_NE(run_export("--format nuscenes --frames 1 --out " + root), 0);
  EXPECT_NE(run_export("--format opv2v --scenario no_such_scenario --frames 1 --out " + root), 0);
  EXPECT_NE(run_export("--format opv2v --frames 0 --out " + root), 0);
}

}  // namespace
}  // namespace actformer::datasets

// Selection for 5 cars x 6 cameras at BEV 50x50 and 200x200: the split MLP
// evaluated only inside the frustum-rasterized R_hit, against the reference
// code's way (the naive Linear(512,128) -> Linear(128,1) concat MLP on every
// (query, camera) pair). With and without the optional ReLU. Same run, so
// compare the ratios.
//
// And the ego's whole selection step on a simulated intersection frame (5
// cars, the ego's defaults): the geometric prior (what the ego sees well,
// then the prior's I) against the shipped learned head (the ego's own fused
// cells, the cached query terms, the head's I), each followed by the
// per-cell camera limit (2 and 3) and eps.
//
//   build/bench/bench_selection --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <random>

#include "common/geometry/hit_set.h"
#include "common/selection/selector_weights.h"
#include "ego/camera_sampling.h"
#include "ego/selection.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "sim_harness/world/world.h"

namespace actformer::ego {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<PartnerCamera> five_cars() {
  const double poses[5][3] = {{0, 0, 0}, {25, 4, kPi}, {-20, -3, 0}, {6, 30, -kPi / 2}, {-4, -35, kPi / 2}};
  const double yaws[] = {0, 55, -55, 180, 110, -110};
  std::vector<PartnerCamera> cams;
  for (int car = 0; car < 5; ++car) {
    for (int i = 0; i < 6; ++i) {
      PartnerCamera c;
      c.car = car;
      c.camera_id = static_cast<uint32_t>(i);
      c.camera.width = 800;
      c.camera.height = 450;
      c.camera.fx = c.camera.fy = geometry::focal_for_fov(70 * kPi / 180, 800);
      c.camera.cx = 400;
      c.camera.cy = 225;
      c.camera.vehicle_T_camera = geometry::camera_mount({1, 0, 1.6}, yaws[i] * kPi / 180);
      c.world_T_vehicle = geometry::make_transform({poses[car][0], poses[car][1], 0}, poses[car][2]);
      cams.push_back(c);
    }
  }
  return cams;
}

struct Fixture {
  geometry::BevGridSpec grid;
  selection::ActiveMlp mlp;
  Eigen::MatrixXf queries;
  std::vector<PartnerCamera> cameras = five_cars();

  Fixture(int side, bool relu) : mlp(selection::ActiveMlp::random(256, 256, 128, relu, 3)) {
    grid.rows = grid.cols = side;
    queries = Eigen::MatrixXf::Random(256, grid.num_cells());
  }
};

void BM_SelectSplitFrustum(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::size_t kept = 0, pairs = 0;
  for (auto _ : state) {
    const MlpSelector selector(f.mlp, f.queries, 0.01);  // query terms: once per frame
    kept = pairs = 0;
    for (const PartnerCamera& cam : f.cameras) {
      CameraSelection sel = score_camera(f.grid, cam, geometry::Mat4::Identity(), &selector, VehicleFootprint{});
      apply_threshold(sel, 0.01);
      pairs += sel.hits.cells.size();
      kept += sel.kept_cells.size();
    }
  }
  state.counters["N_ori"] = static_cast<double>(pairs);
  state.counters["N_act"] = static_cast<double>(kept);
}

void BM_SelectNaiveDense(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), state.range(1) != 0);
  const float threshold = selection::logit_threshold(0.01);
  std::size_t kept = 0, pairs = 0;
  for (auto _ : state) {
    kept = pairs = 0;
    for (const PartnerCamera& cam : f.cameras) {
      auto projector = geometry::CameraProjector::create(cam.camera, cam.world_T_vehicle, geometry::Mat4::Identity());
      const Eigen::VectorXf pe = f.mlp.pose_embedding(ego_to_image(*projector));
      const auto hits = geometry::compute_camera_hits_brute_force(f.grid, *projector);
      std::vector<uint8_t> hit(f.grid.num_cells(), 0);
      for (uint32_t c : hits->cells) hit[c] = 1;
      for (int q = 0; q < f.grid.num_cells(); ++q) {
        const bool keep = f.mlp.naive_logit(f.queries.col(q), pe) > threshold;  // every pair, as the reference does
        pairs += hit[q];
        kept += hit[q] && keep;
      }
    }
  }
  state.counters["N_ori"] = static_cast<double>(pairs);
  state.counters["N_act"] = static_cast<double>(kept);
}

// One simulated frame of the default intersection: the ego's own features and its own samples, the partners' cameras.
struct SimulatedFrame {
  geometry::BevGridSpec grid;
  features::FeatureModel model = *features::load_feature_model("");
  vehicle::FrameFeatures own;
  std::vector<CameraSamples> own_samples;
  std::vector<PartnerCamera> partners;

  SimulatedFrame() {
    const config::Scenario scenario = *sim::load_scenario(sim::kDefaultScenario);
    grid = config::bev_grid_of(scenario);
    auto world = sim::World::create(scenario);
    auto history = std::make_shared<sim::WorldHistory>(2);
    auto frame = std::make_shared<sim::WorldFrame>();
    frame->actors = world->actors();
    history->push(frame);
    for (int v = 0; v < scenario.connected().count(); ++v) {
      sim::SimulatedSensors sensors(scenario, static_cast<uint32_t>(v), history, model);
      const vehicle::FrameFeatures features = *sensors.capture({0, 0, false, 0});
      if (v == 0) own = features;
      for (const vehicle::CameraFeatures& cam : features.cameras) {
        partners.push_back({v, static_cast<uint32_t>(v), cam.camera_id, cam.camera, features.world_T_vehicle});
      }
    }
    partners.erase(partners.begin(), partners.begin() + static_cast<std::ptrdiff_t>(own.cameras.size()));
    for (const vehicle::CameraFeatures& cam : own.cameras) {
      const CameraSelection sel = score_camera(grid, {0, 0, cam.camera_id, cam.camera, own.world_T_vehicle}, own.world_T_vehicle, nullptr, VehicleFootprint{});
      if (auto s = sample_camera(grid, cam, own.world_T_vehicle, own.world_T_vehicle, sel.hits.cells, sel.hits.ref_valid, model, 0)) own_samples.push_back(*s);
    }
  }

  // Scores every partner camera, then the per-cell limit and eps: the kept pairs.
  std::size_t select(const Selector& selector, double eps, int cameras_per_cell) const {
    std::vector<CameraSelection> selections;
    for (const PartnerCamera& cam : partners) selections.push_back(score_camera(grid, cam, own.world_T_vehicle, &selector, VehicleFootprint{}));
    keep_best_per_cell(selections, cameras_per_cell, grid.num_cells());
    std::size_t kept = 0;
    for (CameraSelection& sel : selections) {
      apply_threshold(sel, eps);
      kept += sel.kept_cells.size();
    }
    return kept;
  }
};

void BM_EgoSelectionPrior(benchmark::State& state) {
  const SimulatedFrame f;
  std::size_t kept = 0;
  for (auto _ : state) {
    const GeometricPrior prior(f.grid, ego_sees_well(f.grid, f.own, kDefaultReliableRangeM, kPriorOcclusionMarginM));
    kept = f.select(prior, 0.01, 2);
  }
  state.counters["N_act_partners"] = static_cast<double>(kept);
}

void BM_EgoSelectionLearned(benchmark::State& state) {
  const SimulatedFrame f;
  const config::SelectorWeights weights = *selection::shipped_selector_weights();
  const selection::ActiveMlp mlp = *selection::ActiveMlp::create(weights);
  const QueryTermCache cache(mlp, f.grid, *f.model.embedding);  // once, as the ego makes it
  std::size_t kept = 0;
  for (auto _ : state) {
    PsaFusion own(f.grid);
    for (const CameraSamples& s : f.own_samples) own.add(s);
    const MlpSelector learned(mlp, weights.eps(), cache.terms(own.fuse()));
    kept = f.select(learned, weights.eps(), 3);
  }
  state.counters["N_act_partners"] = static_cast<double>(kept);
}

BENCHMARK(BM_EgoSelectionPrior)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EgoSelectionLearned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelectSplitFrustum)->ArgsProduct({{50, 200}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelectNaiveDense)->ArgsProduct({{50, 200}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace actformer::ego

BENCHMARK_MAIN();

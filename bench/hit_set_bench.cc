// Projection + R_hit for 5 cars x 6 cameras x 4 pillar points, at BEV 50x50
// and 200x200: the frustum raster deciding interior points by interval,
// the same raster projecting every footprint point (the earlier method),
// and brute force, in the same run.
//
//   build/bench/bench_hit_set --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <vector>

#include "common/geometry/hit_set.h"

namespace actformer::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Car {
  Mat4 world_T_vehicle;
  std::vector<PinholeCamera> cameras;
};

// The nuScenes/V2X-Sim layout: front, front-left, front-right, back,
// back-left, back-right; 70 degree FOV (110 for the back camera), 800x450.
std::vector<PinholeCamera> six_camera_rig() {
  const double yaws_deg[] = {0, 55, -55, 180, 110, -110};
  std::vector<PinholeCamera> rig;
  for (double yaw_deg : yaws_deg) {
    PinholeCamera cam;
    cam.width = 800;
    cam.height = 450;
    cam.fx = cam.fy = focal_for_fov((yaw_deg == 180 ? 110 : 70) * kPi / 180, cam.width);
    cam.cx = 400;
    cam.cy = 225;
    cam.vehicle_T_camera = camera_mount({1.0, 0, 1.6}, yaw_deg * kPi / 180);
    rig.push_back(cam);
  }
  return rig;
}

// The ego at the origin and four partners around an intersection.
std::vector<Car> five_cars() {
  const double poses[5][3] = {{0, 0, 0}, {25, 4, kPi}, {-20, -3, 0}, {6, 30, -kPi / 2}, {-4, -35, kPi / 2}};
  std::vector<Car> cars;
  for (const auto& p : poses) cars.push_back({make_transform({p[0], p[1], 0}, p[2]), six_camera_rig()});
  return cars;
}

template <class HitFunction>
void run(benchmark::State& state, HitFunction hits_of) {
  BevGridSpec grid;
  grid.rows = grid.cols = static_cast<int>(state.range(0));
  grid.n_ref = 4;
  const std::vector<Car> cars = five_cars();
  const Mat4 world_T_ego = cars[0].world_T_vehicle;
  std::size_t pairs = 0, tested = 0;
  for (auto _ : state) {
    pairs = tested = 0;
    for (const Car& car : cars) {
      for (const PinholeCamera& cam : car.cameras) {
        auto projector = CameraProjector::create(cam, car.world_T_vehicle, world_T_ego);
        auto hits = hits_of(grid, *projector);
        pairs += hits->cells.size();
        tested += hits->cells_tested;
        benchmark::DoNotOptimize(hits->cells.data());
      }
    }
  }
  state.counters["N_ori"] = static_cast<double>(pairs);
  state.counters["cells_tested"] = static_cast<double>(tested);
}

void BM_HitSetFrustum(benchmark::State& state) { run(state, compute_camera_hits); }
void BM_HitSetFrustumProjectingFootprint(benchmark::State& state) { run(state, compute_camera_hits_projecting_footprint); }
void BM_HitSetBruteForce(benchmark::State& state) { run(state, compute_camera_hits_brute_force); }

BENCHMARK(BM_HitSetFrustum)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HitSetFrustumProjectingFootprint)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HitSetBruteForce)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace actformer::geometry

BENCHMARK_MAIN();

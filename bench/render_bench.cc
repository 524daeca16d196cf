// Renderer: 6 cameras at 800x450 with 200 actors, per vehicle, one core.
// Target: at most 30 ms per vehicle.
//
//   build/bench/bench_render

#include <benchmark/benchmark.h>

#include "common/config/scenario_loader.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::sim {
namespace {

void BM_RenderSixCameras(benchmark::State& state) {
  auto scenario = load_scenario("urban_grid");
  scenario->mutable_traffic()->set_count(static_cast<int>(state.range(0)) / 2);
  scenario->mutable_pedestrians()->set_count(static_cast<int>(state.range(0)) - static_cast<int>(state.range(0)) / 2 -
                                             scenario->connected().count());
  auto world = World::create(*scenario);
  for (int i = 0; i < 5; ++i) world->step();
  const auto rig = config::camera_rig_of(*scenario);
  const auto actors = world->actors();
  const SceneRenderer renderer(world->town());
  std::vector<CameraBuffers> buffers;
  for (auto _ : state) {
    renderer.render_rig(rig, world->vehicle_pose(0), actors, 0, buffers);
    benchmark::DoNotOptimize(buffers[0].rgb.data);
  }
  state.counters["actors"] = static_cast<double>(actors.size());
  state.counters["buildings"] = static_cast<double>(world->town().buildings.size());
}

BENCHMARK(BM_RenderSixCameras)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace actformer::sim

BENCHMARK_MAIN();

// Backbone cost per camera on one core (cv::setNumThreads(1)), image widths
// 400 (400x225) and 800 (800x450), on a simulator-rendered front camera of
// the default scenario (with the sensor effects SimulatedCameras applies):
//   BM_ShippedNetwork:    vehicle::shipped_network()->run() on a CameraFrame
//                         holding that one image (OpenCV dnn forward plus
//                         whatever pre/post-processing OnnxBackbone does, e.g.
//                         resizing to the model's network_input_width);
//   BM_SimulatedBackbone: sim::SimulatedBackbone::run on the same rendered
//                         camera (SimulatedSensors::capture minus render).
//   BM_GivenNetwork:      the same for a network of your own, with
//                         --onnx FILE --model FILE (only then), e.g. one
//                         from actformer_train_backbone, before shipping it.
// Time = ms per camera.
//
//   build/bench/bench_backbone --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   build/bench/bench_backbone --onnx my.onnx --model my.pbtxt --benchmark_filter=Given

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <memory>

#include <opencv2/core.hpp>

#include "common/config/scenario_loader.h"
#include "common/features/feature_model.h"
#include "common/vehicle/shipped_network.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "sim_harness/world/world.h"

namespace actformer {
namespace {

// One rendered frame of vehicle 0 at the given width (16:9), kept alive for both backbones.
struct RenderedFixture {
  std::shared_ptr<sim::WorldHistory> history = std::make_shared<sim::WorldHistory>(2);
  std::unique_ptr<sim::VehicleRenderer> renderer;
  sim::VehicleRenderer::Rendered rendered;
  vehicle::CameraFrame frame;      // one camera: the rig's first (front)
  sim::RenderedFrame sim_input;    // the same camera for the simulated backbone

  explicit RenderedFixture(int width) {
    config::Scenario scenario = *sim::load_scenario(sim::kDefaultScenario);
    scenario.mutable_rig()->set_image_width(width);
    scenario.mutable_rig()->set_image_height(width * 9 / 16);
    auto world = sim::World::create(scenario);
    for (int i = 0; i < 5; ++i) world->step();
    auto wf = std::make_shared<sim::WorldFrame>();
    wf->actors = world->actors();
    history->push(wf);
    renderer = std::make_unique<sim::VehicleRenderer>(scenario, 0, history);
    rendered = *renderer->render_camera_images(0);
    const geometry::PinholeCamera& cam = renderer->rig()[0];
    frame.world_T_vehicle = rendered.world_T_vehicle;
    frame.cameras.push_back({0, renderer->names()[0], cam, rendered.buffers[0].rgb});
    sim_input.vehicle_id = 0;
    sim_input.actors = &rendered.world->actors;
    sim_input.views.push_back({0, renderer->names()[0], cam, rendered.world_T_vehicle * cam.vehicle_T_camera, &rendered.buffers[0]});
  }
};

const RenderedFixture& fixture(int width) {
  static std::map<int, std::unique_ptr<RenderedFixture>> cache;
  auto& f = cache[width];
  if (!f) f = std::make_unique<RenderedFixture>(width);
  return *f;
}

void report_map(benchmark::State& state, const vehicle::CameraFeatures& cam) {
  state.counters["C"] = cam.map.channels;
  state.counters["map_h"] = cam.map.height;
  state.counters["map_w"] = cam.map.width;
}

// --onnx and --model, when given.
std::string given_onnx, given_model;

Result<std::unique_ptr<vehicle::OnnxBackbone>> given_network() {
  auto model = features::load_feature_model(given_model);
  if (!model.is_ok()) return model.status();
  return vehicle::OnnxBackbone::load(given_onnx, *model);
}

void run_network(benchmark::State& state, Result<std::unique_ptr<vehicle::OnnxBackbone>> net) {
  const RenderedFixture& f = fixture(static_cast<int>(state.range(0)));
  if (!net.is_ok()) return state.SkipWithError(net.status().to_string().c_str());
  auto warm = (*net)->run(f.frame);  // first forward allocates
  if (!warm.is_ok()) return state.SkipWithError(warm.status().to_string().c_str());
  for (auto _ : state) {
    auto out = (*net)->run(f.frame);
    benchmark::DoNotOptimize(out);
  }
  report_map(state, warm->front());
}

void BM_ShippedNetwork(benchmark::State& state) { run_network(state, vehicle::shipped_network()); }
void BM_GivenNetwork(benchmark::State& state) { run_network(state, given_network()); }

void BM_SimulatedBackbone(benchmark::State& state) {
  const RenderedFixture& f = fixture(static_cast<int>(state.range(0)));
  const sim::SimulatedBackbone backbone(*features::load_feature_model(""));
  auto warm = backbone.run(f.sim_input);
  if (!warm.is_ok()) return state.SkipWithError(warm.status().to_string().c_str());
  for (auto _ : state) {
    auto out = backbone.run(f.sim_input);
    benchmark::DoNotOptimize(out);
  }
  report_map(state, warm->front());
}

BENCHMARK(BM_ShippedNetwork)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulatedBackbone)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace actformer

// Takes "--onnx X" / "--onnx=X" and "--model ..." out of argv.
void take_network_flags(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string* target = arg.rfind("--onnx", 0) == 0 ? &actformer::given_onnx : arg.rfind("--model", 0) == 0 ? &actformer::given_model : nullptr;
    if (target == nullptr) {
      argv[out++] = argv[i];
    } else if (const auto eq = arg.find('='); eq != std::string::npos) {
      *target = arg.substr(eq + 1);
    } else if (i + 1 < argc) {
      *target = argv[++i];
    }
  }
  argc = out;
}

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  take_network_flags(argc, argv);
  if (!actformer::given_onnx.empty() && !actformer::given_model.empty()) {
    benchmark::RegisterBenchmark("BM_GivenNetwork", actformer::BM_GivenNetwork)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);
  } else if (!actformer::given_onnx.empty() || !actformer::given_model.empty()) {
    std::fprintf(stderr, "bench_backbone: --onnx and --model go together\n");
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

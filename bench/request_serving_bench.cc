// Agent request serving: reprojection + sampling + encoding of ~10k valid
// points (spread over a 200 x 200 grid camera footprint) at C = 256, per codec, for a dense 256-channel map (ONNX-like) and
// for the simulated backbone's 16 channels embedded lazily. Reports time per
// request and the response's bytes; `support` = 1 when the support-pixel
// layout was chosen. Also the whole-map response (feature_map mode).
//
//   build/bench/bench_request_serving --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <random>

#include "agent/request_server.h"
#include "common/features/feature_model.h"
#include "common/geometry/hit_set.h"
#include "common/protocol/messages_io.h"
#include "common/pubsub/messages.h"
#include "common/pubsub/type_support.h"

namespace actformer::agent {
namespace {

using vehicle::CameraFeatures;
using vehicle::FrameFeatures;
using vehicle::FrameRing;

constexpr double kPi = 3.14159265358979323846;

struct Setup {
  std::unique_ptr<FrameRing> ring = std::make_unique<FrameRing>(1);
  msg::QueryRequest request;
  std::size_t points = 0;
};

// `target_points` valid points from cells spread evenly over the camera's footprint.
Setup make_setup(bool lazy, msg::FeatureCodec codec, bool whole_maps, std::size_t target_points) {
  static const features::FeatureModel model = *features::load_feature_model();
  CameraFeatures cam;
  cam.camera.width = 800;
  cam.camera.height = 450;
  cam.camera.fx = cam.camera.fy = geometry::focal_for_fov(70 * kPi / 180, 800);
  cam.camera.cx = 400;
  cam.camera.cy = 225;
  cam.camera.vehicle_T_camera = geometry::camera_mount({1, 0, 1.6}, 0.0);
  cam.map = sampling::FeatureMap(lazy ? 16 : 256, 57, 100);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> value(-1, 1);
  for (float& v : cam.map.data) v = value(rng);
  if (lazy) cam.embedding = model.embedding;
  auto frame = std::make_shared<FrameFeatures>();
  frame->frame_id = 1;
  frame->world_T_vehicle = geometry::make_transform({20, 0, 0}, kPi);  // facing the ego
  frame->cameras.push_back(cam);
  Setup setup;
  setup.ring->push(frame);

  geometry::BevGridSpec grid;
  grid.rows = grid.cols = 200;
  auto projector = geometry::CameraProjector::create(cam.camera, frame->world_T_vehicle, geometry::Mat4::Identity());
  const geometry::CameraHits hits = *geometry::compute_camera_hits(grid, *projector);
  const std::size_t step = std::max<std::size_t>(1, hits.num_valid_points() / target_points);
  std::vector<uint32_t> cells;
  for (std::size_t i = 0; i < hits.cells.size() && setup.points < target_points; i += step) {
    cells.push_back(hits.cells[i]);
    setup.points += static_cast<std::size_t>(__builtin_popcount(hits.ref_valid[i]));
  }
  protocol::RequestHeader h;
  h.target_agent_id = 1;
  h.frame_id = 1;
  h.codec = codec;
  h.whole_maps = whole_maps;
  setup.request = protocol::make_query_request(h, grid, {{0, cells}});
  return setup;
}

void BM_Serve(benchmark::State& state) {
  const bool lazy = state.range(0) != 0, whole = state.range(2) != 0;
  const auto codec = static_cast<msg::FeatureCodec>(state.range(1));
  Setup setup = make_setup(lazy, codec, whole, static_cast<std::size_t>(state.range(3)));
  RequestServer server(1);
  msg::FeatureResponse response;
  for (auto _ : state) {
    response = server.serve(setup.request, *setup.ring);
    benchmark::DoNotOptimize(response.cameras().data());
  }
  state.SetLabel(std::string(lazy ? "embedded16" : "dense256") + "/" +
                 (codec == msg::CODEC_FP32 ? "fp32" : codec == msg::CODEC_FP16 ? "fp16" : "int8") +
                 (whole ? "/whole_map" : "/samples"));
  state.counters["points"] = static_cast<double>(setup.points);
  state.counters["response_bytes"] =
      static_cast<double>(pubsub::type_support<msg::FeatureResponse>().serialized_size(&response));
  state.counters["support"] = !whole && response.cameras()[0].layout() == msg::PAYLOAD_SUPPORT_PIXELS;
}

// Args: embedded (0/1), codec, whole maps (0/1), target valid points.
BENCHMARK(BM_Serve)
    ->ArgsProduct({{0, 1}, {msg::CODEC_FP32, msg::CODEC_FP16, msg::CODEC_INT8}, {0}, {10000}})
    ->Args({1, msg::CODEC_FP16, 0, 300})
    ->Args({1, msg::CODEC_FP16, 1, 10000})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace actformer::agent

BENCHMARK_MAIN();

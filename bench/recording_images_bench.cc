// What recording one camera image costs (recording/run/camera_images.h):
// a rendered 800x450 camera of the default scene, downscaled and
// JPEG-encoded by jpeg_image at several widths; OpenCV's area averaging
// straight to a width (the tests' oracle: jpeg_image reaches 320 in two
// cheaper stages, 2x by area then bilinear); the encoding alone of an image
// already small; and what a writer does per image into an MCAP file. One
// core. A 5-car run records 6 such images per vehicle-frame: 30 at about
// 0.2 ms at the default 240 px (0.3 ms at 320), some 6 ms of CPU a frame.
//
//   build/bench/bench_recording_images

#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/config/scenario_loader.h"
#include <cstdio>

#include "recording/mcap/mcap_writer.h"
#include "recording/run/camera_images.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::recording {
namespace {

// The front camera of vehicle 0 at frame 5 of the default scenario.
const cv::Mat& rendered_camera() {
  static const cv::Mat image = [] {
    auto scenario = sim::load_scenario("intersection");
    auto world = sim::World::create(*scenario);
    for (int i = 0; i < 5; ++i) world->step();
    const sim::SceneRenderer renderer(world->town());
    std::vector<sim::CameraBuffers> buffers;
    renderer.render_rig(config::camera_rig_of(*scenario), world->vehicle_pose(0), world->actors(), 0, buffers);
    return buffers[0].rgb.clone();
  }();
  return image;
}

void BM_JpegImage(benchmark::State& state) {
  const cv::Mat& image = rendered_camera();
  const ImageEncoding encoding{static_cast<int>(state.range(0)), 75};
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto jpeg = jpeg_image(image, encoding, "cam", 1);
    bytes = jpeg->data().size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["jpeg_bytes"] = static_cast<double>(bytes);
}

void BM_DownscaleOnly(benchmark::State& state) {
  const cv::Mat& image = rendered_camera();
  const int width = static_cast<int>(state.range(0));
  const cv::Size target(width, image.rows * width / image.cols);
  for (auto _ : state) {
    cv::Mat out;
    cv::resize(image, out, target, 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_EncodeOnly(benchmark::State& state) {
  const cv::Mat& image = rendered_camera();
  const int width = static_cast<int>(state.range(0));
  cv::Mat small;
  cv::resize(image, small, {width, image.rows * width / image.cols}, 0, 0, cv::INTER_AREA);
  for (auto _ : state) {
    std::vector<uint8_t> jpeg;
    cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 75});
    benchmark::DoNotOptimize(jpeg.data());
  }
}

// The whole of what a writer does for one image, into an MCAP file's
// chunks (closed every 1 MiB): jpeg_image serialized and written (0), or,
// for comparison, a spool that defers the encoding (1): the first stage
// of the downscale alone (2x by area, 400 x 225), its bytes written as
// they are. The spool saves only about a fifth (measured 2026-12-22: 296
// vs 231 us), as moving 270 kB costs about what encoding does here.
void BM_ImageIntoMcap(benchmark::State& state) {
  const cv::Mat& image = rendered_camera();
  const bool spool = state.range(0) == 1;
  const ImageEncoding encoding{320, 75};
  const std::string path = "/tmp/bench_recording_images.mcap";
  auto writer = McapWriter::open(path, McapWriterOptions{});
  const uint16_t id = *(*writer)->add_channel({"/cam", "protobuf", {"x", "protobuf", "y"}});
  uint64_t t = 0;
  for (auto _ : state) {
    std::string bytes;
    if (spool) {
      cv::Mat half;
      cv::resize(image, half, {image.cols / 2, image.rows / 2}, 0, 0, cv::INTER_AREA);
      bytes.assign(reinterpret_cast<const char*>(half.data), half.total() * half.elemSize());
    } else {
      bytes = jpeg_image(image, encoding, "cam", t)->SerializeAsString();
    }
    benchmark::DoNotOptimize((*writer)->write(id, ++t, bytes));
  }
  (void)(*writer)->close();
  std::remove(path.c_str());
  state.SetLabel(spool ? "spool 400x225 unencoded" : "jpeg 320");
}

BENCHMARK(BM_ImageIntoMcap)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JpegImage)->Arg(160)->Arg(200)->Arg(240)->Arg(320)->Arg(400)->Arg(800)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DownscaleOnly)->Arg(320)->Arg(400)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EncodeOnly)->Arg(320)->Arg(400)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace actformer::recording

BENCHMARK_MAIN();

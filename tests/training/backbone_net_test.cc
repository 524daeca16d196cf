// The image backbone (training/backbone_net.h) and its ONNX export
// (training/onnx_export.h): the output is ceil(H / 8) x ceil(W / 8) x C for
// any size, OpenCV's dnn running the exported file through OnnxBackbone
// computes libtorch's forward pass, the bytes are the same for the same
// weights, and the onnx package's checker (a reader we did not write)
// accepts the file.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include <onnx/onnx_pb.h>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "common/vehicle/onnx_backbone.h"
#include "training/backbone_net.h"
#include "training/backbone_trainer.h"
#include "training/onnx_export.h"

namespace actformer::training {
namespace {

int ceil8(int n) { return (n + 7) / 8; }

// A seeded net whose biases are not all zero, so that a ReLU of the export
// that went wrong (or a dead channel) shows in the comparison.
BackboneNet make_net(uint64_t seed, BackboneNetOptions options = {}) {
  torch::manual_seed(seed);
  BackboneNet net(options);
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters()) {
    if (p.key().find("bias") != std::string::npos) p.value().uniform_(-0.1, 0.1);
  }
  return net;
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid()) + ".onnx"; }

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The BGR image as libtorch's input: [1, 3, H, W] RGB / 255.
torch::Tensor rgb_tensor(const cv::Mat& bgr) {
  const torch::Tensor hwc = torch::from_blob(bgr.data, {bgr.rows, bgr.cols, 3}, torch::kUInt8).to(torch::kFloat32) / 255.0;
  return hwc.flip({2}).permute({2, 0, 1}).unsqueeze(0).contiguous();
}

TEST(BackboneNet, OutputIsCeilEighthOfTheImageForAnySize) {
  torch::manual_seed(1);
  BackboneNet net(BackboneNetOptions{.channels = 12, .width = 16});
  torch::NoGradGuard no_grad;
  const std::pair<int, int> sizes[] = {{400, 225}, {403, 227}, {203, 117}, {64, 48}, {8, 8}, {1, 1}, {9, 17}, {800, 450}};
  for (const auto& [w, h] : sizes) {
    const torch::Tensor out = net->forward(torch::rand({2, 3, h, w}));
    EXPECT_EQ(out.sizes(), (std::vector<int64_t>{2, 12, ceil8(h), ceil8(w)})) << w << "x" << h;
  }
  EXPECT_EQ(net->forward(torch::rand({1, 3, 225, 400})).sizes(), (std::vector<int64_t>{1, 12, 29, 50}));
}

TEST(BackboneNet, DefaultsAndLayersAreTheDocumentedArchitecture) {
  torch::manual_seed(2);
  BackboneNet net(BackboneNetOptions{});
  EXPECT_EQ(net->options.channels, 32);
  EXPECT_EQ(net->options.width, 32);
  const std::vector<BackboneLayer> layers = net->layers();
  ASSERT_EQ(layers.size(), 8u);
  const char* names[] = {"c1", "c2", "c3", "d1", "d2", "d3", "d4", "out"};
  const int strides[] = {2, 2, 2, 1, 1, 1, 1, 1}, dilations[] = {1, 1, 1, 1, 2, 4, 8, 1};
  const int64_t outs[] = {16, 24, 32, 32, 32, 32, 32, 32}, kernels[] = {3, 3, 3, 3, 3, 3, 3, 1};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(layers[i].name, names[i]);
    EXPECT_EQ(layers[i].stride, strides[i]);
    EXPECT_EQ(layers[i].dilation, dilations[i]);
    EXPECT_EQ(layers[i].padding, kernels[i] == 3 ? dilations[i] : 0);
    EXPECT_EQ(layers[i].relu, i < 7);
    EXPECT_EQ(layers[i].weight.size(0), outs[i]);
    EXPECT_EQ(layers[i].weight.size(2), kernels[i]);
    EXPECT_EQ(layers[i].bias.size(0), outs[i]);
    // layers() hands out the module's own parameters (a trainer's updates show).
    EXPECT_TRUE(layers[i].weight.is_same(net->named_parameters()[std::string(names[i]) + ".weight"]));
  }
  EXPECT_EQ(net->parameters().size(), 16u);
}

TEST(BackboneNet, SameSeedSameWeights) {
  const std::string a = *onnx_bytes(make_net(7)), b = *onnx_bytes(make_net(7)), c = *onnx_bytes(make_net(8));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(BackboneOnnx, ExportIsDeterministic) {
  const BackboneNet net = make_net(3);
  const std::string first = temp_path("deterministic_a"), second = temp_path("deterministic_b");
  ASSERT_TRUE(export_onnx(net, first).is_ok());
  ASSERT_TRUE(export_onnx(net, second).is_ok());
  const std::string a = read_bytes(first), b = read_bytes(second);
  EXPECT_GT(a.size(), 4u * 30000u);  // every weight is in the file
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, *onnx_bytes(net));
  std::remove(first.c_str());
  std::remove(second.c_str());
}

TEST(BackboneOnnx, GraphIsTheDocumentedInterface) {
  const BackboneNet net = make_net(4, BackboneNetOptions{.channels = 20, .width = 24});
  onnx::ModelProto model;
  ASSERT_TRUE(model.ParseFromString(*onnx_bytes(net)));
  EXPECT_EQ(model.producer_name(), "actformer_train_backbone");
  ASSERT_EQ(model.opset_import_size(), 1);
  EXPECT_EQ(model.opset_import(0).domain(), "");
  EXPECT_EQ(model.opset_import(0).version(), 11);
  const onnx::GraphProto& g = model.graph();
  ASSERT_EQ(g.input_size(), 1);
  EXPECT_EQ(g.input(0).name(), "image");
  const onnx::TensorShapeProto& in = g.input(0).type().tensor_type().shape();
  ASSERT_EQ(in.dim_size(), 4);
  EXPECT_EQ(in.dim(0).dim_value(), 1);
  EXPECT_EQ(in.dim(1).dim_value(), 3);
  EXPECT_EQ(in.dim(2).dim_param(), "height");
  EXPECT_EQ(in.dim(3).dim_param(), "width");
  ASSERT_EQ(g.output_size(), 1);
  EXPECT_EQ(g.output(0).name(), "features");
  EXPECT_EQ(g.output(0).type().tensor_type().shape().dim(1).dim_value(), 20);
  EXPECT_EQ(g.initializer_size(), 16);
  int convs = 0, relus = 0;
  for (const onnx::NodeProto& node : g.node()) {
    convs += node.op_type() == "Conv";
    relus += node.op_type() == "Relu";
  }
  EXPECT_EQ(convs, 8);
  EXPECT_EQ(relus, 7);
  EXPECT_EQ(g.node(g.node_size() - 1).op_type(), "Conv");  // the features are not ReLU'd
  EXPECT_EQ(g.node(g.node_size() - 1).output(0), "features");
}

TEST(BackboneOnnx, OnnxCheckerAcceptsTheFile) {
  const std::string path = temp_path("checker");
  ASSERT_TRUE(export_onnx(make_net(5), path).is_ok());
  const std::string command =
      "/usr/bin/python3 -c \"import onnx,sys; m=onnx.load(sys.argv[1]); onnx.checker.check_model(m, full_check=True)\" " + path;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::remove(path.c_str());
}

// A learned feature model for a network of 32 channels that takes `geometry`.
features::FeatureModel geometry_model(vehicle::NetworkGeometry geometry) {
  config::FeatureModel config;
  config.set_name("rays_test");
  config.set_channels(32);
  config.set_network_input_rays(geometry.rays);
  config.set_network_input_ground_depth(geometry.ground_depth);
  for (int i = 0; i < 16 * 32; ++i) config.add_decoder(i % 33 == 0 ? 1.f : 0.f);
  return *features::make_feature_model(config, "test");
}

// OpenCV's dnn, fed by OnnxBackbone (blobFromImage, 1/255, swapRB, and with
// `geometry` its planes), against libtorch's forward pass on the same
// pixels (the trainer's network_input), every value.
void expect_opencv_equals_libtorch(int width, int height, uint64_t seed, vehicle::NetworkGeometry geometry = {}) {
  const bool planes = geometry.planes() > 0;
  BackboneNet net = make_net(seed, BackboneNetOptions{.channels = 32, .width = 32, .rays = geometry.rays, .ground_depth = geometry.ground_depth});
  const std::string path = temp_path("equal_" + std::to_string(width) + "x" + std::to_string(height) + "_" + std::to_string(geometry.planes()));
  ASSERT_TRUE(export_onnx(net, path).is_ok());
  auto backbone = planes ? vehicle::OnnxBackbone::load(path, geometry_model(geometry)) : vehicle::OnnxBackbone::load(path, 8);
  ASSERT_TRUE(backbone.is_ok()) << backbone.status().message();
  cv::theRNG().state = seed;
  vehicle::CameraImage view{1, "CAM_TEST", {}, cv::Mat(height, width, CV_8UC3)};
  cv::randu(view.bgr, 0, 256);
  view.camera.width = width;
  view.camera.height = height;
  view.camera.fx = view.camera.fy = 0.6 * width;
  view.camera.cx = 0.5 * width + 3;
  view.camera.cy = 0.5 * height - 2;
  view.camera.vehicle_T_camera = geometry::camera_mount({0, 0, 1.6}, 0.0);  // 1.6 m above the ground: the ground plane is in view
  BackboneSample sample;
  sample.bgr = view.bgr;
  sample.camera = view.camera;
  vehicle::CameraFrame frame;
  frame.cameras = {view};
  auto out = (*backbone)->run(frame);
  ASSERT_TRUE(out.is_ok()) << out.status().message();
  const sampling::FeatureMapView map = out->at(0).map.view();
  ASSERT_EQ(map.channels, 32);
  ASSERT_EQ(map.width, ceil8(width));
  ASSERT_EQ(map.height, ceil8(height));

  torch::NoGradGuard no_grad;
  const torch::Tensor input = planes ? network_input({&sample}, geometry) : rgb_tensor(view.bgr);
  if (planes) {
    EXPECT_TRUE(torch::equal(network_input({&sample}, {}), rgb_tensor(view.bgr))) << "the trainer's RGB input is the test's";
  }
  const torch::Tensor expected = net->forward(input)[0].contiguous();  // [C, h, w]
  const auto e = expected.accessor<float, 3>();
  double worst = 0, largest = 0;
  int nonzero = 0;
  for (int c = 0; c < map.channels; ++c) {
    for (int y = 0; y < map.height; ++y) {
      for (int x = 0; x < map.width; ++x) {
        worst = std::max(worst, static_cast<double>(std::abs(map.pixel(x, y)[c] - e[c][y][x])));
        largest = std::max(largest, static_cast<double>(std::abs(e[c][y][x])));
        nonzero += e[c][y][x] != 0.0f;
      }
    }
  }
  std::printf("%dx%d: max |opencv - libtorch| = %.3g (largest |value| %.3g)\n", width, height, worst, largest);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(largest, 0.1);  // not a trivially zero network
  EXPECT_GT(nonzero, map.channels * map.width * map.height / 2);
  std::remove(path.c_str());
}

TEST(BackboneOnnx, OpenCvEqualsLibtorch400x225) { expect_opencv_equals_libtorch(400, 225, 11); }
TEST(BackboneOnnx, OpenCvEqualsLibtorchAtAnOddSize) { expect_opencv_equals_libtorch(203, 117, 12); }
TEST(BackboneOnnx, OpenCvEqualsLibtorchWithRayChannels) { expect_opencv_equals_libtorch(400, 225, 13, {.rays = true}); }
TEST(BackboneOnnx, OpenCvEqualsLibtorchWithRaysAndGroundDepth) {
  expect_opencv_equals_libtorch(400, 225, 14, {.rays = true, .ground_depth = true});
}

// Measured, not asserted, and run by hand (8 s; --gtest_also_run_disabled_tests
// --gtest_filter='*Timings'): OpenCV dnn's forward on one thread, and
// libtorch's forward + backward of a batch of 8 on one and two threads. On
// shared cores libgomp's spinning threads can make two threads several times
// slower than one (OMP_WAIT_POLICY=passive avoids it).
TEST(BackboneOnnx, DISABLED_Timings) {
  const BackboneNet net = make_net(13);
  const std::string path = temp_path("timing");
  ASSERT_TRUE(export_onnx(net, path).is_ok());
  cv::setNumThreads(1);
  cv::dnn::Net dnn = cv::dnn::readNetFromONNX(path);
  for (const auto& [w, h] : {std::pair{400, 225}, std::pair{800, 450}}) {
    cv::Mat bgr(h, w, CV_8UC3);
    cv::randu(bgr, 0, 256);
    const cv::Mat blob = cv::dnn::blobFromImage(bgr, 1.0 / 255.0, cv::Size(), cv::Scalar(), true);
    dnn.setInput(blob);
    dnn.forward();  // warm-up
    const int runs = 20;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < runs; ++i) {
      dnn.setInput(blob);
      dnn.forward();
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / runs;
    std::printf("OpenCV dnn forward %dx%d, 1 thread: %.2f ms\n", w, h, ms);
  }
  BackboneNet train = make_net(14);
  const torch::Tensor images = torch::rand({8, 3, 225, 400});
  auto step = [&] {
    train->zero_grad();
    train->forward(images).square().mean().backward();
  };
  for (int threads : {1, 2}) {
    torch::set_num_threads(threads);
    step();  // warm-up
    const int runs = 5;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < runs; ++i) step();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / runs;
    std::printf("libtorch forward + backward, batch 8 of 400x225, %d thread(s): %.1f ms\n", threads, ms);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace actformer::training

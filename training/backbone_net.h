#pragma once
// The image backbone as a libtorch module: RGB images in [0, 1] to the
// C-channel feature maps a vehicle serves at stride 8, the network
// common/vehicle/onnx_backbone.h runs once training/onnx_export.h has
// written it as ONNX. Fully convolutional and made of Conv2d and ReLU only,
// so OpenCV's dnn computes exactly this function:
//   c1 3->16, c2 16->24, c3 24->width: 3x3, stride 2, pad 1, ReLU
//     (each gives ceil(n / 2), so the three give ceil(n / 8));
//   d1..d4 width->width: 3x3, stride 1, dilation = pad = 1, 2, 4, 8, ReLU
//     (context without losing resolution);
//   out width->channels: 1x1, no ReLU (the served features).
// Every conv has a bias. Weights are Kaiming-normal (fan in; ReLU gain for
// the layers followed by ReLU, linear gain for `out`), biases zero, drawn
// from torch's generator: the caller seeds it (torch::manual_seed).

#include <string>
#include <vector>

#include <torch/torch.h>

#include "common/vehicle/network_geometry.h"

namespace actformer::training {

struct BackboneNetOptions {
  int channels = 32;  // C, the served channels (the output)
  int width = 32;     // hidden channels at stride 8
  // The input has the camera-geometry planes of
  // common/vehicle/network_geometry.h after RGB, as OnnxBackbone makes them
  // for a model with network_input_rays / network_input_ground_depth (the
  // camera's geometry, which depth and position need): rays (two planes),
  // then the ground-plane depth (one).
  bool rays = false;
  bool ground_depth = false;
  vehicle::NetworkGeometry geometry() const { return {rays, ground_depth}; }
  int input_channels() const { return 3 + geometry().planes(); }
};

// One conv of the network, in forward order, as the exporter writes it.
struct BackboneLayer {
  std::string name;       // "c1", ..., "out": the module's registered name
  torch::Tensor weight;   // [out, in, k, k] (the module's own parameter)
  torch::Tensor bias;     // [out]
  int stride = 1;
  int padding = 0;        // the same on all four sides
  int dilation = 1;
  bool relu = false;      // followed by a ReLU
};

struct BackboneNetImpl : torch::nn::Module {
  static constexpr int kStride = 8;  // output pixel = kStride x kStride image pixels

  explicit BackboneNetImpl(const BackboneNetOptions& options);

  // images [B, input_channels(), H, W] float, RGB in [0, 1] (then the rays) -> features [B, C, ceil(H/8), ceil(W/8)]
  torch::Tensor forward(const torch::Tensor& images);

  // The convs in forward order with their hyper-parameters.
  std::vector<BackboneLayer> layers() const;

  BackboneNetOptions options;
  torch::nn::Conv2d c1{nullptr}, c2{nullptr}, c3{nullptr};
  torch::nn::Conv2d d1{nullptr}, d2{nullptr}, d3{nullptr}, d4{nullptr};
  torch::nn::Conv2d out{nullptr};
};
TORCH_MODULE(BackboneNet);

}  // namespace actformer::training

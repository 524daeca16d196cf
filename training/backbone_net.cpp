#include "training/backbone_net.h"

#include <stdexcept>

namespace actformer::training {
namespace {

struct ConvSpec {
  const char* name;
  int kernel, stride, padding, dilation;
  bool relu;
};

// The architecture, in forward order (backbone_net.h).
constexpr ConvSpec kSpecs[] = {
    {"c1", 3, 2, 1, 1, true}, {"c2", 3, 2, 1, 1, true}, {"c3", 3, 2, 1, 1, true},
    {"d1", 3, 1, 1, 1, true}, {"d2", 3, 1, 2, 2, true}, {"d3", 3, 1, 4, 4, true}, {"d4", 3, 1, 8, 8, true},
    {"out", 1, 1, 0, 1, false},
};

torch::nn::Conv2d make_conv(int in, int out, const ConvSpec& spec) {
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(in, out, spec.kernel)
                             .stride(spec.stride)
                             .padding(spec.padding)
                             .dilation(spec.dilation)
                             .bias(true));
  torch::NoGradGuard no_grad;
  if (spec.relu) {
    torch::nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanIn, torch::kReLU);
  } else {
    torch::nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanIn, torch::kLinear);
  }
  torch::nn::init::zeros_(conv->bias);
  return conv;
}

}  // namespace

BackboneNetImpl::BackboneNetImpl(const BackboneNetOptions& options_) : options(options_) {
  if (options.channels <= 0 || options.width <= 0) {
    throw std::invalid_argument("BackboneNet: channels and width must be positive");
  }
  const int w = options.width;
  const int ins[] = {options.input_channels(), 16, 24, w, w, w, w, w};
  const int outs[] = {16, 24, w, w, w, w, w, options.channels};
  torch::nn::Conv2d* slots[] = {&c1, &c2, &c3, &d1, &d2, &d3, &d4, &out};
  for (int i = 0; i < 8; ++i) *slots[i] = register_module(kSpecs[i].name, make_conv(ins[i], outs[i], kSpecs[i]));
}

torch::Tensor BackboneNetImpl::forward(const torch::Tensor& images) {
  torch::nn::Conv2d* slots[] = {&c1, &c2, &c3, &d1, &d2, &d3, &d4, &out};
  torch::Tensor x = images;
  for (int i = 0; i < 8; ++i) {
    x = (*slots[i])->forward(x);
    if (kSpecs[i].relu) x = torch::relu(x);
  }
  return x;
}

std::vector<BackboneLayer> BackboneNetImpl::layers() const {
  const torch::nn::Conv2d* slots[] = {&c1, &c2, &c3, &d1, &d2, &d3, &d4, &out};
  std::vector<BackboneLayer> result;
  for (int i = 0; i < 8; ++i) {
    const ConvSpec& spec = kSpecs[i];
    const torch::nn::Conv2d& conv = *slots[i];
    result.push_back({spec.name, conv->weight, conv->bias, spec.stride, spec.padding, spec.dilation, spec.relu});
  }
  return result;
}

}  // namespace actformer::training

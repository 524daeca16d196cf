#pragma once
// The backbone written as ONNX (opset 11) for common/vehicle/onnx_backbone.h:
// graph input "image" float [1, 3, height, width] (RGB in [0, 1], symbolic
// height and width), output "features" float [1, C, ceil(height / 8),
// ceil(width / 8)]; one Conv node per conv (kernel_shape, strides, pads,
// dilations, group 1) with its weight and bias as float initializers, and a
// Relu node after each conv that has one. The bytes are a function of the
// weights alone (deterministic protobuf serialization, no time stamps).

#include <string>

#include "common/core/status.h"
#include "training/backbone_net.h"

namespace actformer::training {

inline constexpr const char* kBackboneProducer = "actformer_train_backbone";
inline constexpr const char* kBackboneInput = "image";
inline constexpr const char* kBackboneOutput = "features";
inline constexpr int kBackboneOpset = 11;

// The serialized onnx::ModelProto.
Result<std::string> onnx_bytes(const BackboneNet& net);

// onnx_bytes written to `path` (replaced whole: written beside it, renamed).
Status export_onnx(const BackboneNet& net, const std::string& path);

}  // namespace actformer::training

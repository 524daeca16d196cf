#pragma once
// The image backbone this project ships (models/backbone.onnx, trained by
// scripts/train-backbone) and its feature model (models/backbone.pbtxt:
// channels, stride, the learned decoder, the projection), both built into
// every binary that links this layer, so containers and installs have them.

#include <memory>
#include <string>

#include "common/features/feature_model.h"
#include "common/vehicle/onnx_backbone.h"

namespace actformer::vehicle {

// The embedded files' bytes.
const std::string& shipped_network_onnx();
const std::string& shipped_network_model();

// The shipped feature model, parsed once.
Result<features::FeatureModel> shipped_feature_model();
// A new instance of the shipped network (OpenCV nets are not shared between threads).
Result<std::unique_ptr<OnnxBackbone>> shipped_network();

}  // namespace actformer::vehicle

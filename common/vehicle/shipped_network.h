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
// A new instance of the shipped network (OpenCV nets are not shared between
// threads), serving through `model`: the shipped model by default, or one
// derived from it (a refitted projection, actformer_fit_projection), whose
// projection the network then offers. A model that describes another
// network (channels, stride, input width, input planes or object frame) is
// refused by name.
Result<std::unique_ptr<OnnxBackbone>> shipped_network();
Result<std::unique_ptr<OnnxBackbone>> shipped_network(const features::FeatureModel& model);

}  // namespace actformer::vehicle

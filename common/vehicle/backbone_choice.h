#pragma once
// What a vehicle's --backbone and --model resolve to (config::BackboneKind):
//   net:  the shipped network and its feature model (shipped_network.h),
//         or a --model derived from it (its projection is what agents serve);
//   sim:  the simulator's oracle backbone (made by the simulator, not here)
//         and the built-in simulated feature model;
//   onnx: a user's ONNX file, with the feature model its --model names.
// A --model path, when given, replaces the kind's default model.

#include <memory>
#include <string>
#include <vector>

#include "actformer/config/record.pb.h"
#include "common/features/feature_model.h"
#include "common/vehicle/onnx_backbone.h"

namespace actformer::vehicle {

// The feature model of a backbone kind; errors name the flag.
Result<features::FeatureModel> feature_model_for(config::BackboneKind backbone, const std::string& model_path);

// The network of `net` (the shipped one) or `onnx` (the file); an error for `sim`.
Result<std::unique_ptr<OnnxBackbone>> network_for(config::BackboneKind backbone, const std::string& onnx_path,
                                                  const features::FeatureModel& model);

// The models every ego knows without being told: the shipped network's and
// the built-in simulated one, so a partner running either is decoded.
std::vector<features::FeatureModel> built_in_models();

}  // namespace actformer::vehicle

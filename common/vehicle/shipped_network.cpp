#include "common/vehicle/shipped_network.h"

namespace actformer::vehicle {

Result<features::FeatureModel> shipped_feature_model() {
  static const Result<features::FeatureModel> model = features::parse_feature_model(shipped_network_model(), "models/backbone.pbtxt");
  return model;
}

Result<std::unique_ptr<OnnxBackbone>> shipped_network() {
  auto model = shipped_feature_model();
  if (!model.is_ok()) return model.status();
  return OnnxBackbone::from_bytes(shipped_network_onnx(), *model, "models/backbone.onnx");
}

}  // namespace actformer::vehicle

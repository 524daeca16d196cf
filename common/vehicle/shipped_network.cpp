#include "common/vehicle/shipped_network.h"

#include <utility>

namespace actformer::vehicle {

Result<features::FeatureModel> shipped_feature_model() {
  static const Result<features::FeatureModel> model = features::parse_feature_model(shipped_network_model(), "models/backbone.pbtxt");
  return model;
}

Result<std::unique_ptr<OnnxBackbone>> shipped_network() {
  auto model = shipped_feature_model();
  if (!model.is_ok()) return model.status();
  return shipped_network(*model);
}

Result<std::unique_ptr<OnnxBackbone>> shipped_network(const features::FeatureModel& model) {
  auto shipped = shipped_feature_model();
  if (!shipped.is_ok()) return shipped.status();
  const config::FeatureModel &a = model.config, &b = shipped->config;
  // What the network's weights fix: the model's value, then the network's.
  const std::pair<const char*, std::pair<int32_t, int32_t>> fields[] = {
      {"channels", {a.channels(), b.channels()}},
      {"stride", {a.stride(), b.stride()}},
      {"network_input_width", {a.network_input_width(), b.network_input_width()}},
      {"network_input_rays", {a.network_input_rays(), b.network_input_rays()}},
      {"network_input_ground_depth", {a.network_input_ground_depth(), b.network_input_ground_depth()}},
      {"object_frame", {a.object_frame(), b.object_frame()}},
  };
  for (const auto& [field, values] : fields) {
    if (values.first != values.second) {
      return Status::invalid_argument("feature model '" + model.name() + "' does not describe the shipped network: " + field + " " +
                                      std::to_string(values.first) + ", the network's " + std::to_string(values.second));
    }
  }
  return OnnxBackbone::from_bytes(shipped_network_onnx(), model, "models/backbone.onnx");
}

}  // namespace actformer::vehicle

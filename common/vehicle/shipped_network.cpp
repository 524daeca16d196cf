#include "common/vehicle/shipped_network.h"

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
  const auto refuse = [&model](const std::string& field, int32_t got, int32_t want) {
    return Status::invalid_argument("feature model '" + model.name() + "' does not describe the shipped network: " + field + " " +
                                    std::to_string(got) + ", the network's " + std::to_string(want));
  };
  if (a.channels() != b.channels()) return refuse("channels", a.channels(), b.channels());
  if (a.stride() != b.stride()) return refuse("stride", a.stride(), b.stride());
  if (a.network_input_width() != b.network_input_width()) return refuse("network_input_width", a.network_input_width(), b.network_input_width());
  if (a.network_input_rays() != b.network_input_rays()) return refuse("network_input_rays", a.network_input_rays(), b.network_input_rays());
  if (a.network_input_ground_depth() != b.network_input_ground_depth()) {
    return refuse("network_input_ground_depth", a.network_input_ground_depth(), b.network_input_ground_depth());
  }
  if (a.object_frame() != b.object_frame()) return refuse("object_frame", a.object_frame(), b.object_frame());
  return OnnxBackbone::from_bytes(shipped_network_onnx(), model, "models/backbone.onnx");
}

}  // namespace actformer::vehicle

#include "common/vehicle/backbone_choice.h"

#include "common/vehicle/shipped_network.h"

namespace actformer::vehicle {

Result<features::FeatureModel> feature_model_for(config::BackboneKind backbone, const std::string& model_path) {
  if (!model_path.empty()) {
    auto model = features::load_feature_model(model_path);
    if (!model.is_ok()) return Status::invalid_argument("--model: " + model.status().message());
    return model;
  }
  switch (backbone) {
    case config::BACKBONE_NET: return shipped_feature_model();
    case config::BACKBONE_SIM: return features::load_feature_model();
    case config::BACKBONE_ONNX: return Status::invalid_argument("--backbone onnx needs --model: the feature model of the network's channels");
    default: return Status::invalid_argument("unknown backbone");
  }
}

Result<std::unique_ptr<OnnxBackbone>> network_for(config::BackboneKind backbone, const std::string& onnx_path,
                                                  const features::FeatureModel& model) {
  if (backbone == config::BACKBONE_ONNX) {
    if (onnx_path.empty()) return Status::invalid_argument("--backbone onnx needs --onnx FILE");
    return OnnxBackbone::load(onnx_path, model);
  }
  if (!onnx_path.empty()) return Status::invalid_argument("--onnx is for --backbone onnx");
  if (backbone == config::BACKBONE_NET) return shipped_network(model);
  return Status::invalid_argument("the sim backbone is not a network");
}

std::vector<features::FeatureModel> built_in_models() {
  std::vector<features::FeatureModel> models;
  for (config::BackboneKind kind : {config::BACKBONE_NET, config::BACKBONE_SIM}) {
    auto model = feature_model_for(kind, "");
    if (model.is_ok()) models.push_back(std::move(model).value());
  }
  return models;
}

}  // namespace actformer::vehicle

#pragma once
// The loaded feature model: channel count, stride, the C x 16 embedding
// with orthonormal columns (so the ego decodes with its transpose), noise.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"
#include "common/core/status.h"

namespace actformer::features {

struct FeatureModel {
  config::FeatureModel config;
  // C x kSemanticChannels; shared so feature maps can reference it cheaply.
  std::shared_ptr<const Eigen::MatrixXf> embedding;

  int channels() const { return config.channels(); }
  int stride() const { return config.stride(); }
  const config::NoiseModel& noise() const { return config.noise(); }
};

// Empty path: the default model. Otherwise a Protobuf text (.pbtxt) or
// binary file; errors name the file and field.
Result<FeatureModel> load_feature_model(const std::string& path = "");
Result<FeatureModel> make_feature_model(config::FeatureModel config, const std::string& source);

}  // namespace actformer::features

#pragma once
// The loaded feature model: channel count, stride, the C x 16 embedding
// with orthonormal columns (so the ego decodes with its transpose), noise,
// and its name and digest, which agents advertise and the ego matches.

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"
#include "common/core/status.h"

namespace actformer::features {

// The longest model name accepted (it travels in every AgentPose).
inline constexpr std::size_t kMaxModelName = 64;

struct FeatureModel {
  config::FeatureModel config;
  // C x kSemanticChannels; shared so feature maps can reference it cheaply.
  std::shared_ptr<const Eigen::MatrixXf> embedding;
  // k x C with orthonormal rows, for CODEC_PROJECTED; null when the model has none.
  std::shared_ptr<const Eigen::MatrixXf> projection;
  // projection * embedding (k x kSemanticChannels), made once: what the
  // projected codec applies to semantic vectors, and (transposed) what
  // decodes its k values to semantic channels. Null without a projection.
  std::shared_ptr<const Eigen::MatrixXf> projected_embedding;
  // FNV-1a 64 over the name, channels, stride, embedding and projection values: two
  // models with the same digest decode features the same way.
  uint64_t digest = 0;

  const std::string& name() const { return config.name(); }

  int channels() const { return config.channels(); }
  int projection_rank() const { return projection ? static_cast<int>(projection->rows()) : 0; }
  int stride() const { return config.stride(); }
  const config::NoiseModel& noise() const { return config.noise(); }
};

// Empty path: the default model. Otherwise a Protobuf text (.pbtxt) or
// binary file; errors name the file and field.
Result<FeatureModel> load_feature_model(const std::string& path = "");
Result<FeatureModel> make_feature_model(config::FeatureModel config, const std::string& source);

}  // namespace actformer::features

#pragma once
// The loaded feature model: channel count, stride, how served channels
// decode to the 16 semantic ones, the projection of the projected codec,
// the simulated backbone's noise, and the name and digest agents advertise
// and the ego matches.
//
// Every model decodes linearly: semantic = B^T f, B the decoding basis
// (channels x 16). A simulated model has an embedding E with orthonormal
// columns (the backbone serves E s for semantic s) and B = E; a learned
// model has a decoder D (16 x channels) and B = D^T, and no embedding.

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
  // Simulated models: C x kSemanticChannels, shared so feature maps can
  // reference it cheaply. Null for a learned model.
  std::shared_ptr<const Eigen::MatrixXf> embedding;
  // C x kSemanticChannels: semantic = basis^T f. The embedding itself for a
  // simulated model, the decoder's transpose for a learned one.
  std::shared_ptr<const Eigen::MatrixXf> basis;
  // k x C with orthonormal rows, for CODEC_PROJECTED; null when the model has none.
  std::shared_ptr<const Eigen::MatrixXf> projection;
  // projection * embedding (k x kSemanticChannels): what the projected
  // codec applies to a simulated backbone's semantic vectors. Null without
  // a projection or an embedding.
  std::shared_ptr<const Eigen::MatrixXf> projected_embedding;
  // k x kSemanticChannels: the k values y = P f decode to semantic = G^T y.
  // G is the model's projection_decoder when it has one, else P B (so
  // semantic = B^T P^T y, P^T y never formed). Null without a projection.
  std::shared_ptr<const Eigen::MatrixXf> projected_basis;
  // FNV-1a 64 over the name, channels, stride, embedding (or decoder),
  // projection and projection decoder values: two models with the same
  // digest decode features the same way.
  uint64_t digest = 0;

  const std::string& name() const { return config.name(); }

  int channels() const { return config.channels(); }
  int projection_rank() const { return projection ? static_cast<int>(projection->rows()) : 0; }
  int stride() const { return config.stride(); }
  bool learned() const { return embedding == nullptr; }
  const config::NoiseModel& noise() const { return config.noise(); }
};

// Empty path: the default (simulated) model. Otherwise a Protobuf text
// (.pbtxt) or binary file; errors name the file and field.
Result<FeatureModel> load_feature_model(const std::string& path = "");
// A model from Protobuf text or binary bytes; `source` names them in errors.
Result<FeatureModel> parse_feature_model(const std::string& bytes, const std::string& source);
Result<FeatureModel> make_feature_model(config::FeatureModel config, const std::string& source);

// A C x 16 matrix with orthonormal columns from a seeded Gaussian matrix
// (SplitMix64 + Box-Muller, then QR): the default embedding of a model
// without explicit values.
Eigen::MatrixXf generated_embedding(int channels, uint64_t seed);

}  // namespace actformer::features

#include "common/features/feature_model.h"

#include "common/config/config_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/QR>
#include <google/protobuf/text_format.h>

#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

// Orthonormal columns from a seeded Gaussian matrix (SplitMix64 + Box-Muller, then QR).
Eigen::MatrixXf generated_embedding(int channels, uint64_t seed) {
  uint64_t state = seed;
  auto next = [&state] {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  Eigen::MatrixXd gaussian(channels, kSemanticChannels);
  for (int i = 0; i < gaussian.size(); ++i) {
    gaussian(i) = std::sqrt(-2.0 * std::log(1.0 - next())) * std::cos(2.0 * 3.14159265358979323846 * next());
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian);
  return (qr.householderQ() * Eigen::MatrixXd::Identity(channels, kSemanticChannels)).cast<float>();
}

uint64_t digest_of(const config::FeatureModel& config, const Eigen::MatrixXf& embedding, const Eigen::MatrixXf* projection) {
  uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&hash](const void* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<const uint8_t*>(data)[i]) * 0x100000001b3ull;
  };
  mix(config.name().data(), config.name().size());
  const int32_t layout[2] = {config.channels(), config.stride()};
  mix(layout, sizeof layout);
  mix(embedding.data(), sizeof(float) * static_cast<std::size_t>(embedding.size()));
  if (projection) mix(projection->data(), sizeof(float) * static_cast<std::size_t>(projection->size()));
  return hash;
}

// The projection of `config`, if any: k x C with orthonormal rows.
Result<std::shared_ptr<const Eigen::MatrixXf>> projection_of(const config::FeatureModel& config, const std::string& source) {
  if (config.projection_size() == 0 && config.projection_rank() == 0) return std::shared_ptr<const Eigen::MatrixXf>();
  const int k = config.projection_rank(), c = config.channels();
  if (k < 1 || k > c) return Status::invalid_argument(source + ": projection_rank: must be in [1, channels], got " + std::to_string(k));
  if (config.projection_size() != k * c) {
    return Status::invalid_argument(source + ": projection: needs projection_rank x channels = " + std::to_string(k * c) +
                                    " values, got " + std::to_string(config.projection_size()));
  }
  Eigen::MatrixXf p = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(config.projection().data(), k, c);
  const float error = (p * p.transpose() - Eigen::MatrixXf::Identity(k, k)).cwiseAbs().maxCoeff();
  if (!(error < 1e-3f)) return Status::invalid_argument(source + ": projection: rows are not orthonormal");
  return std::make_shared<const Eigen::MatrixXf>(std::move(p));
}

}  // namespace

Result<FeatureModel> make_feature_model(config::FeatureModel config, const std::string& source) {
  if (config.channels() < kSemanticChannels || config.channels() > 4096) {
    return Status::invalid_argument(source + ": channels: must be in [16, 4096], got " + std::to_string(config.channels()));
  }
  if (config.stride() < 1 || config.stride() > 64) {
    return Status::invalid_argument(source + ": stride: must be in [1, 64], got " + std::to_string(config.stride()));
  }
  Eigen::MatrixXf embedding;
  if (config.embedding_size() == 0) {
    embedding = generated_embedding(config.channels(), config.embedding_seed());
  } else {
    if (config.embedding_size() != config.channels() * kSemanticChannels) {
      return Status::invalid_argument(source + ": embedding: needs channels x 16 = " +
                                      std::to_string(config.channels() * kSemanticChannels) + " values, got " +
                                      std::to_string(config.embedding_size()));
    }
    embedding = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        config.embedding().data(), config.channels(), kSemanticChannels);
    const float error = (embedding.transpose() * embedding - Eigen::MatrixXf::Identity(kSemanticChannels, kSemanticChannels))
                            .cwiseAbs()
                            .maxCoeff();
    if (!(error < 1e-4f)) return Status::invalid_argument(source + ": embedding: columns are not orthonormal");
  }
  const config::NoiseModel& n = config.noise();
  for (double p : {n.miss_probability_small(), n.miss_probability_hidden(), n.min_visible_fraction()}) {
    if (!(p >= 0 && p <= 1)) return Status::invalid_argument(source + ": noise: probabilities must be in [0, 1]");
  }
  if (!(n.depth_sigma_base_m() >= 0 && n.depth_sigma_per_m() >= 0 && n.false_positives_per_camera() >= 0 &&
        n.feature_sigma() >= 0)) {
    return Status::invalid_argument(source + ": noise: sigmas and rates must be non-negative");
  }
  if (config.name().empty() || config.name().size() > kMaxModelName) {
    return Status::invalid_argument(source + ": name: 1 to " + std::to_string(kMaxModelName) + " characters");
  }
  auto projection = projection_of(config, source);
  if (!projection.is_ok()) return projection.status();
  FeatureModel model;
  model.config = std::move(config);
  model.projection = std::move(projection).value();
  if (model.projection) model.projected_embedding = std::make_shared<const Eigen::MatrixXf>(*model.projection * embedding);
  model.digest = digest_of(model.config, embedding, model.projection.get());
  model.embedding = std::make_shared<const Eigen::MatrixXf>(std::move(embedding));
  return model;
}

Result<FeatureModel> load_feature_model(const std::string& path) {
  if (path.empty()) return make_feature_model(config::FeatureModel(), "default model");
  auto bytes = config::read_config_file(path);
  if (!bytes.is_ok()) return bytes.status();
  config::FeatureModel config;
  if (!google::protobuf::TextFormat::ParseFromString(*bytes, &config) && !config.ParseFromString(*bytes)) {
    return Status::invalid_argument(path + ": neither Protobuf text nor binary FeatureModel");
  }
  return make_feature_model(std::move(config), path);
}

}  // namespace actformer::features

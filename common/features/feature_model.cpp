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

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

uint64_t digest_of(const config::FeatureModel& config, const Eigen::MatrixXf& coding, const Eigen::MatrixXf* projection,
                   const Eigen::MatrixXf* projection_decoder) {
  uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&hash](const void* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<const uint8_t*>(data)[i]) * 0x100000001b3ull;
  };
  mix(config.name().data(), config.name().size());
  const int32_t layout[2] = {config.channels(), config.stride()};
  mix(layout, sizeof layout);
  mix(coding.data(), sizeof(float) * static_cast<std::size_t>(coding.size()));
  if (projection) mix(projection->data(), sizeof(float) * static_cast<std::size_t>(projection->size()));
  if (projection_decoder) mix(projection_decoder->data(), sizeof(float) * static_cast<std::size_t>(projection_decoder->size()));
  if (config.object_frame() != config::OBJECT_FRAME_CAMERA) {
    const int32_t frame = config.object_frame();
    mix(&frame, sizeof frame);
  }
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
  Eigen::MatrixXf p = Eigen::Map<const RowMajor>(config.projection().data(), k, c);
  const float error = (p * p.transpose() - Eigen::MatrixXf::Identity(k, k)).cwiseAbs().maxCoeff();
  if (!(error < 1e-3f)) return Status::invalid_argument(source + ": projection: rows are not orthonormal");
  return std::make_shared<const Eigen::MatrixXf>(std::move(p));
}

// The projection's own decoder G, if any: k x 16, for a model with a projection.
Result<std::shared_ptr<const Eigen::MatrixXf>> projection_decoder_of(const config::FeatureModel& config, const std::string& source) {
  if (config.projection_decoder_size() == 0) return std::shared_ptr<const Eigen::MatrixXf>();
  const int k = config.projection_rank();
  if (config.projection_size() == 0) return Status::invalid_argument(source + ": projection_decoder: the model has no projection");
  if (config.projection_decoder_size() != k * kSemanticChannels) {
    return Status::invalid_argument(source + ": projection_decoder: needs projection_rank x 16 = " + std::to_string(k * kSemanticChannels) +
                                    " values, got " + std::to_string(config.projection_decoder_size()));
  }
  Eigen::MatrixXf g = Eigen::Map<const RowMajor>(config.projection_decoder().data(), k, kSemanticChannels);
  if (!g.allFinite()) return Status::invalid_argument(source + ": projection_decoder: values must be finite");
  return std::make_shared<const Eigen::MatrixXf>(std::move(g));
}

// A simulated model's embedding: C x 16, orthonormal columns.
Result<Eigen::MatrixXf> embedding_of(const config::FeatureModel& config, const std::string& source) {
  if (config.channels() < kSemanticChannels) {
    return Status::invalid_argument(source + ": channels: a simulated model needs at least 16, got " + std::to_string(config.channels()));
  }
  if (config.embedding_size() == 0) return generated_embedding(config.channels(), config.embedding_seed());
  if (config.embedding_size() != config.channels() * kSemanticChannels) {
    return Status::invalid_argument(source + ": embedding: needs channels x 16 = " + std::to_string(config.channels() * kSemanticChannels) +
                                    " values, got " + std::to_string(config.embedding_size()));
  }
  Eigen::MatrixXf embedding = Eigen::Map<const RowMajor>(config.embedding().data(), config.channels(), kSemanticChannels);
  const float error =
      (embedding.transpose() * embedding - Eigen::MatrixXf::Identity(kSemanticChannels, kSemanticChannels)).cwiseAbs().maxCoeff();
  if (!(error < 1e-4f)) return Status::invalid_argument(source + ": embedding: columns are not orthonormal");
  return embedding;
}

// A learned model's decoding basis: the decoder (16 x C) transposed.
Result<Eigen::MatrixXf> decoder_basis_of(const config::FeatureModel& config, const std::string& source) {
  if (config.embedding_size() != 0) return Status::invalid_argument(source + ": a model has an embedding or a decoder, not both");
  if (config.decoder_size() != config.channels() * kSemanticChannels) {
    return Status::invalid_argument(source + ": decoder: needs 16 x channels = " + std::to_string(config.channels() * kSemanticChannels) +
                                    " values, got " + std::to_string(config.decoder_size()));
  }
  Eigen::MatrixXf decoder = Eigen::Map<const RowMajor>(config.decoder().data(), kSemanticChannels, config.channels());
  if (!decoder.allFinite()) return Status::invalid_argument(source + ": decoder: values must be finite");
  return Eigen::MatrixXf(decoder.transpose());
}

Status check_common_fields(const config::FeatureModel& config, const std::string& source) {
  if (config.channels() < 1 || config.channels() > 4096) {
    return Status::invalid_argument(source + ": channels: must be in [1, 4096], got " + std::to_string(config.channels()));
  }
  if (config.stride() < 1 || config.stride() > 64) {
    return Status::invalid_argument(source + ": stride: must be in [1, 64], got " + std::to_string(config.stride()));
  }
  if (config.network_input_width() < 0 || config.network_input_width() > 8192) {
    return Status::invalid_argument(source + ": network_input_width: must be in [0, 8192]");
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
  return Status::ok();
}

}  // namespace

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

Result<FeatureModel> make_feature_model(config::FeatureModel config, const std::string& source) {
  if (Status s = check_common_fields(config, source); !s.is_ok()) return s;
  const bool learned = config.decoder_size() > 0;
  if (config.object_frame() != config::OBJECT_FRAME_CAMERA && !learned) {
    return Status::invalid_argument(source + ": object_frame: a simulated model's attributes are in the camera frame (only a decoder may set it)");
  }
  auto coding = learned ? decoder_basis_of(config, source) : embedding_of(config, source);
  if (!coding.is_ok()) return coding.status();
  auto projection = projection_of(config, source);
  if (!projection.is_ok()) return projection.status();
  auto projection_decoder = projection_decoder_of(config, source);
  if (!projection_decoder.is_ok()) return projection_decoder.status();
  FeatureModel model;
  model.config = std::move(config);
  model.projection = std::move(projection).value();
  // The digest mixes the embedding of a simulated model and the decoder
  // (row-major 16 x C, i.e. the basis' column-major bytes) of a learned one.
  model.digest = digest_of(model.config, *coding, model.projection.get(), projection_decoder->get());
  model.basis = std::make_shared<const Eigen::MatrixXf>(std::move(coding).value());
  if (!learned) model.embedding = model.basis;
  if (model.projection) {
    auto projected = std::make_shared<const Eigen::MatrixXf>(*model.projection * *model.basis);
    if (!learned) model.projected_embedding = projected;
    model.projected_basis = *projection_decoder ? std::move(projection_decoder).value() : projected;
  }
  return model;
}

Result<FeatureModel> parse_feature_model(const std::string& bytes, const std::string& source) {
  config::FeatureModel config;
  if (!google::protobuf::TextFormat::ParseFromString(bytes, &config) && !config.ParseFromString(bytes)) {
    return Status::invalid_argument(source + ": neither Protobuf text nor binary FeatureModel");
  }
  return make_feature_model(std::move(config), source);
}

Result<FeatureModel> load_feature_model(const std::string& path) {
  if (path.empty()) return make_feature_model(config::FeatureModel(), "default model");
  auto bytes = config::read_config_file(path);
  if (!bytes.is_ok()) return bytes.status();
  return parse_feature_model(*bytes, path);
}

}  // namespace actformer::features

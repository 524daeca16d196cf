#pragma once
// Quantization of feature vectors for the wire: n vectors of C floats.
//   CODEC_FP32: raw little-endian floats, exact.
//   CODEC_FP16: IEEE half floats; relative error <= 2^-11 for normal values.
//   CODEC_INT8: per-channel symmetric int8, scale_c = max_i |x_ic| / 127;
//               absolute error <= scale_c / 2.
//   CODEC_PROJECTED: as fp16; the values are the k channels of a feature
//               model's projection (projection.h), which the caller applies.

#include <cstdint>
#include <vector>

#include "actformer/msg/common_types.h"
#include "common/core/status.h"

namespace actformer::codec {

struct EncodedFeatures {
  std::vector<uint8_t> payload;
  std::vector<float> scales;  // per channel for int8, empty otherwise
};

// `values` holds n * channels floats, vector-major.
EncodedFeatures encode_features(msg::FeatureCodec codec, const float* values, std::size_t n, int channels);
// Fails if the codec is unknown, if the payload or scales do not hold
// exactly n vectors of `channels`, or if a decoded value is not finite.
Result<std::vector<float>> decode_features(msg::FeatureCodec codec, const std::vector<uint8_t>& payload,
                                           const std::vector<float>& scales, std::size_t n, int channels);
std::size_t bytes_per_value(msg::FeatureCodec codec);

}  // namespace actformer::codec

#include "common/codec/feature_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <Eigen/Core>

#include "common/codec/codec_names.h"

namespace actformer::codec {

std::size_t bytes_per_value(msg::FeatureCodec codec) {
  switch (codec) {
    case msg::CODEC_FP32: return 4;
    case msg::CODEC_FP16: return 2;
    case msg::CODEC_INT8: return 1;
    case msg::CODEC_PROJECTED: return 2;
  }
  return 4;
}

EncodedFeatures encode_features(msg::FeatureCodec codec, const float* values, std::size_t n, int channels) {
  const std::size_t count = n * static_cast<std::size_t>(channels);
  EncodedFeatures out;
  out.payload.resize(count * bytes_per_value(codec));
  if (count == 0) {
    // nothing to copy (values may be null)
  } else if (codec == msg::CODEC_FP32) {
    std::memcpy(out.payload.data(), values, count * sizeof(float));
  } else if (codec == msg::CODEC_FP16 || codec == msg::CODEC_PROJECTED) {
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::half h(values[i]);
      std::memcpy(&out.payload[2 * i], &h, 2);
    }
  } else {
    out.scales.assign(static_cast<std::size_t>(channels), 0.f);
    for (std::size_t i = 0; i < count; ++i) {
      float& s = out.scales[i % channels];
      s = std::max(s, std::abs(values[i]));
    }
    for (float& s : out.scales) s = s > 0 ? s / 127.f : 1.f;
    for (std::size_t i = 0; i < count; ++i) {
      const float q = std::round(values[i] / out.scales[i % channels]);
      out.payload[i] = static_cast<uint8_t>(static_cast<int8_t>(std::clamp(q, -127.f, 127.f)));
    }
  }
  return out;
}

Result<std::vector<float>> decode_features(msg::FeatureCodec codec, const std::vector<uint8_t>& payload,
                                           const std::vector<float>& scales, std::size_t n, int channels) {
  if (static_cast<uint32_t>(codec) > msg::CODEC_PROJECTED) {
    return Status::invalid_argument("unknown feature codec " + std::to_string(static_cast<int64_t>(codec)));
  }
  if (channels <= 0) return Status::invalid_argument("feature vectors need at least one channel");
  if (n > payload.size()) {  // every codec spends at least one byte per value: also keeps n * channels from overflowing
    return Status::invalid_argument(std::string(codec_name(codec)) + " payload of " + std::to_string(payload.size()) +
                                    " bytes cannot hold " + std::to_string(n) + " vectors");
  }
  const std::size_t count = n * static_cast<std::size_t>(channels);
  if (payload.size() != count * bytes_per_value(codec)) {
    return Status::invalid_argument(std::string(codec_name(codec)) + " payload has " + std::to_string(payload.size()) +
                                    " bytes, expected " + std::to_string(count * bytes_per_value(codec)));
  }
  if (codec == msg::CODEC_INT8 ? scales.size() != static_cast<std::size_t>(channels) : !scales.empty()) {
    return Status::invalid_argument("feature scales do not match the codec");
  }
  std::vector<float> values(count);
  if (count == 0) {
    // nothing to decode
  } else if (codec == msg::CODEC_FP32) {
    std::memcpy(values.data(), payload.data(), count * sizeof(float));
  } else if (codec == msg::CODEC_FP16 || codec == msg::CODEC_PROJECTED) {
    for (std::size_t i = 0; i < count; ++i) {
      Eigen::half h;
      std::memcpy(&h, &payload[2 * i], 2);
      values[i] = static_cast<float>(h);
    }
  } else {
    for (float s : scales) {
      if (!std::isfinite(s) || s <= 0) return Status::invalid_argument("int8 scale is not a positive finite number");
    }
    for (std::size_t i = 0; i < count; ++i) values[i] = static_cast<int8_t>(payload[i]) * scales[i % channels];
  }
  for (float v : values) {
    if (!std::isfinite(v)) return Status::invalid_argument("decoded feature value is not finite");
  }
  return values;
}

}  // namespace actformer::codec

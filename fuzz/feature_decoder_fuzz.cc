// The feature decoder and dequantiser on arbitrary bytes. Input: codec (any
// 32-bit value), channels (int16), vector count (uint16), scale count
// (uint16), then the scales (float32 each) and the payload. An accepted payload must give exactly n x channels finite values.

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "common/codec/feature_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 10) return 0;
  int32_t codec;
  int16_t channels16;
  uint16_t n16, scales16;
  std::memcpy(&codec, data, 4);
  std::memcpy(&channels16, data + 4, 2);  // also zero and negative
  std::memcpy(&n16, data + 6, 2);
  std::memcpy(&scales16, data + 8, 2);
  const int channels = channels16;
  const std::size_t n = n16, n_scales = scales16;
  std::size_t pos = 10;
  std::vector<float> scales;
  for (std::size_t i = 0; i < n_scales && pos + 4 <= size; ++i, pos += 4) {
    float s;
    std::memcpy(&s, data + pos, 4);
    scales.push_back(s);
  }
  const std::vector<uint8_t> payload(data + pos, data + size);
  auto values = actformer::codec::decode_features(static_cast<actformer::msg::FeatureCodec>(codec), payload, scales, n, channels);
  if (!values.is_ok()) return 0;
  if (values->size() != n * static_cast<std::size_t>(channels)) std::abort();
  for (float v : *values) {
    if (!std::isfinite(v)) std::abort();
  }
  return 0;
}

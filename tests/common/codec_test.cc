// Mask and feature codecs: round trips, the size rule, and malformed input.

#include <gtest/gtest.h>

#include <random>

#include "common/codec/feature_codec.h"
#include "common/codec/mask_codec.h"

namespace actformer::codec {
namespace {

std::vector<uint32_t> random_cells(std::mt19937_64& rng, uint32_t n, double density, bool clustered) {
  std::vector<uint32_t> cells;
  std::bernoulli_distribution on(density);
  bool run = false;
  for (uint32_t i = 0; i < n; ++i) {
    if (clustered) {
      if (on(rng) && on(rng)) run = !run;
      if (run) cells.push_back(i);
    } else if (on(rng)) {
      cells.push_back(i);
    }
  }
  return cells;
}

TEST(MaskCodec, RoundTripsAndPicksTheSmaller) {
  std::mt19937_64 rng(3);
  int saw_bitset = 0, saw_runs = 0;
  for (int i = 0; i < 300; ++i) {
    const uint32_t n = 1 + static_cast<uint32_t>(rng() % 40000);
    const auto cells = random_cells(rng, n, std::uniform_real_distribution<double>(0, 1)(rng), i % 2 == 0);
    const EncodedMask mask = encode_mask(cells, n);
    EXPECT_EQ(mask.data.size(), std::min(encode_bitset(cells, n).size(), encode_run_length(cells, n).size()));
    auto decoded = decode_mask(mask.encoding, mask.data, n);
    ASSERT_TRUE(decoded.is_ok()) << decoded.status().message();
    ASSERT_EQ(*decoded, cells);
    for (auto encoding : {msg::MASK_BITSET, msg::MASK_RUN_LENGTH}) {
      const auto data = encoding == msg::MASK_BITSET ? encode_bitset(cells, n) : encode_run_length(cells, n);
      ASSERT_EQ(*decode_mask(encoding, data, n), cells);
    }
    (mask.encoding == msg::MASK_BITSET ? saw_bitset : saw_runs)++;
  }
  EXPECT_GT(saw_bitset, 10);
  EXPECT_GT(saw_runs, 10);
}

TEST(MaskCodec, HandComputedRunLength) {
  // 10 cells, set {2, 3, 4, 8}: runs 2 unset, 3 set, 3 unset, 1 set, 1 unset.
  EXPECT_EQ(encode_run_length({2, 3, 4, 8}, 10), (std::vector<uint8_t>{2, 3, 3, 1, 1}));
  EXPECT_EQ(encode_bitset({2, 3, 4, 8}, 10), (std::vector<uint8_t>{0x1c, 0x01}));
  EXPECT_EQ(encode_run_length({}, 300), (std::vector<uint8_t>{0xac, 0x02}));  // varint 300
}

TEST(MaskCodec, MalformedMasksAreRejected) {
  EXPECT_FALSE(decode_mask(msg::MASK_BITSET, {0xff}, 16).is_ok());        // too short
  EXPECT_FALSE(decode_mask(msg::MASK_BITSET, {0xff, 0x04}, 10).is_ok());  // padding bit set
  EXPECT_FALSE(decode_mask(msg::MASK_RUN_LENGTH, {5, 6}, 10).is_ok());    // runs past the grid
  EXPECT_FALSE(decode_mask(msg::MASK_RUN_LENGTH, {5}, 10).is_ok());       // covers too few
  EXPECT_FALSE(decode_mask(msg::MASK_RUN_LENGTH, {0x80}, 10).is_ok());    // truncated varint
  EXPECT_FALSE(decode_mask(static_cast<msg::MaskEncoding>(9), {}, 10).is_ok());
}

TEST(FeatureCodec, RoundTripsWithinTheirBounds) {
  std::mt19937_64 rng(9);
  const int c = 64;
  const std::size_t n = 500;
  std::vector<float> values(n * c);
  std::normal_distribution<float> normal(0.f, 3.f);
  for (float& v : values) v = normal(rng);
  values[7] = 0.f;

  auto fp32 = encode_features(msg::CODEC_FP32, values.data(), n, c);
  EXPECT_EQ(fp32.payload.size(), n * c * 4);
  EXPECT_EQ(*decode_features(msg::CODEC_FP32, fp32.payload, fp32.scales, n, c), values);

  auto fp16 = encode_features(msg::CODEC_FP16, values.data(), n, c);
  EXPECT_EQ(fp16.payload.size(), n * c * 2);
  auto half = *decode_features(msg::CODEC_FP16, fp16.payload, fp16.scales, n, c);
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_LE(std::abs(half[i] - values[i]), std::abs(values[i]) * 0x1p-11f + 1e-7f) << i;
  }

  auto int8 = encode_features(msg::CODEC_INT8, values.data(), n, c);
  EXPECT_EQ(int8.payload.size(), n * c);
  ASSERT_EQ(int8.scales.size(), static_cast<std::size_t>(c));
  auto q = *decode_features(msg::CODEC_INT8, int8.payload, int8.scales, n, c);
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_LE(std::abs(q[i] - values[i]), 0.5f * int8.scales[i % c] * (1 + 1e-5f)) << i;
  }
}

TEST(FeatureCodec, MalformedPayloadsAreRejected) {
  const std::vector<float> values(8, 1.f);
  auto enc = encode_features(msg::CODEC_INT8, values.data(), 2, 4);
  EXPECT_FALSE(decode_features(msg::CODEC_INT8, enc.payload, enc.scales, 3, 4).is_ok());
  EXPECT_FALSE(decode_features(msg::CODEC_INT8, enc.payload, {1.f}, 2, 4).is_ok());
  EXPECT_FALSE(decode_features(msg::CODEC_INT8, enc.payload, {1.f, -1.f, 1.f, 1.f}, 2, 4).is_ok());
  std::vector<uint8_t> nan_bytes(4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_bytes.data(), &nan, 4);
  EXPECT_FALSE(decode_features(msg::CODEC_FP32, nan_bytes, {}, 1, 1).is_ok());
}

}  // namespace
}  // namespace actformer::codec

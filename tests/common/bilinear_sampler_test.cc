// BilinearSampler against cv::remap (INTER_LINEAR, BORDER_CONSTANT 0) and
// hand-computed cases. cv::remap quantizes coordinates to 1/32 pixel
// (INTER_BITS = 5), so the oracle comparison uses feature coordinates on
// that lattice, where its weights are exact; the half-pixel convention is
// applied by hand: feature x = u / stride - 0.5.

#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "common/sampling/bilinear_sampler.h"

namespace actformer::sampling {
namespace {

FeatureMap random_map(int c, int h, int w, uint64_t seed) {
  FeatureMap map(c, h, w);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> value(-4.f, 4.f);
  for (float& v : map.data) v = value(rng);
  return map;
}

// Channel `ch` of the HWC map as an OpenCV image.
cv::Mat channel_plane(const FeatureMap& map, int ch) {
  cv::Mat plane(map.height, map.width, CV_32F);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) plane.at<float>(y, x) = map.view().pixel(x, y)[ch];
  }
  return plane;
}

TEST(BilinearSampler, MatchesCvRemapOnTheSubpixelLattice) {
  const int channels = 16, height = 17, width = 23, stride = 8;
  const FeatureMap map = random_map(channels, height, width, 3);
  auto sampler = BilinearSampler::create(map.view(), stride);
  ASSERT_TRUE(sampler.is_ok());

  // Feature coordinates on the 1/32 lattice, spanning beyond every border.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> fx32(-3 * 32, (width + 2) * 32), fy32(-3 * 32, (height + 2) * 32);
  const int n = 4000;
  cv::Mat map_x(1, n, CV_32F), map_y(1, n, CV_32F);
  for (int i = 0; i < n; ++i) {
    map_x.at<float>(0, i) = fx32(rng) / 32.f;
    map_y.at<float>(0, i) = fy32(rng) / 32.f;
  }
  std::vector<float> got(static_cast<size_t>(n) * channels);
  for (int i = 0; i < n; ++i) {
    const double u = (map_x.at<float>(0, i) + 0.5) * stride, v = (map_y.at<float>(0, i) + 0.5) * stride;
    sampler->sample(u, v, &got[static_cast<size_t>(i) * channels]);
  }
  double max_diff = 0;
  int partially_outside = 0;
  for (int ch = 0; ch < channels; ++ch) {
    cv::Mat want;
    cv::remap(channel_plane(map, ch), want, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    for (int i = 0; i < n; ++i) {
      max_diff = std::max(max_diff, std::abs(double(got[static_cast<size_t>(i) * channels + ch]) - want.at<float>(0, i)));
    }
  }
  for (int i = 0; i < n; ++i) {
    const float x = map_x.at<float>(0, i), y = map_y.at<float>(0, i);
    partially_outside += (x < 0 || y < 0 || x > width - 1 || y > height - 1);
  }
  EXPECT_LT(max_diff, 1e-5);
  EXPECT_GT(partially_outside, 500) << "the sample should exercise the zero padding";
}

class HandCases : public ::testing::Test {
 protected:
  // 2 channels, 2x3 map; channel 0 = 10 * y + x, channel 1 = 1.
  void SetUp() override {
    map_ = FeatureMap(2, 2, 3);
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) {
        map_.pixel(x, y)[0] = 10.f * y + x;
        map_.pixel(x, y)[1] = 1.f;
      }
    }
  }
  std::array<float, 2> at(double u, double v, int stride = 4) {
    auto sampler = BilinearSampler::create(map_.view(), stride);
    EXPECT_TRUE(sampler.is_ok());
    std::array<float, 2> out{};
    sampler->sample(u, v, out.data());
    return out;
  }
  FeatureMap map_;
};

TEST_F(HandCases, PixelCentresReturnTheirValue) {
  // Pixel (x, y) centre is image point ((x + 0.5) * stride, (y + 0.5) * stride).
  EXPECT_FLOAT_EQ(at(2, 2)[0], 0.f);
  EXPECT_FLOAT_EQ(at(10, 6)[0], 12.f);
  EXPECT_FLOAT_EQ(at(10, 6)[1], 1.f);
}

TEST_F(HandCases, MidpointsAverage) {
  EXPECT_FLOAT_EQ(at(4, 2)[0], 0.5f);   // between x=0 and x=1
  EXPECT_FLOAT_EQ(at(4, 4)[0], 5.5f);   // centre of 0, 1, 10, 11
  EXPECT_FLOAT_EQ(at(4, 4)[1], 1.f);
}

TEST_F(HandCases, ImageCornerIsAQuarterOfTheCornerPixel) {
  // (0, 0) -> feature (-0.5, -0.5): only pixel (0, 0) is inside, weight 1/4.
  EXPECT_FLOAT_EQ(at(0, 0)[1], 0.25f);
  // (12, 8) -> feature (2.5, 1.5): only pixel (2, 1) = 12 is inside, weight 1/4.
  EXPECT_FLOAT_EQ(at(12, 8)[0], 3.f);
  EXPECT_FLOAT_EQ(at(12, 8)[1], 0.25f);
}

TEST_F(HandCases, EdgeHalfWayOutsideIsHalf) {
  // (0, 2) -> feature (-0.5, 0): pixel (0, 0) with weight 1/2.
  EXPECT_FLOAT_EQ(at(0, 2)[1], 0.5f);
  EXPECT_FLOAT_EQ(at(0, 2)[0], 0.f);
  // (0, 6) -> feature (-0.5, 1): pixel (0, 1) = 10 with weight 1/2.
  EXPECT_FLOAT_EQ(at(0, 6)[0], 5.f);
}

TEST_F(HandCases, FarOutsideIsZero) {
  EXPECT_EQ(at(-100, 3)[1], 0.f);
  EXPECT_EQ(at(3, 1e9)[1], 0.f);
}

TEST_F(HandCases, StrideScalesCoordinates) {
  // Stride 1: (1.5, 0.5) is pixel (1, 0) centre.
  EXPECT_FLOAT_EQ(at(1.5, 0.5, 1)[0], 1.f);
}

}  // namespace
}  // namespace actformer::sampling

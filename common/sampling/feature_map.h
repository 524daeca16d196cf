#pragma once
// A C-channel feature map, pixel-major (HWC): the `channels` floats of pixel
// (x, y) start at data[(y * width + x) * channels]. One feature pixel covers
// `stride` x `stride` image pixels.

#include <cstddef>
#include <vector>

namespace actformer::sampling {

struct FeatureMapView {
  const float* data = nullptr;
  int channels = 0;
  int height = 0;
  int width = 0;

  const float* pixel(int x, int y) const { return data + (static_cast<std::size_t>(y) * width + x) * channels; }
};

struct FeatureMap {
  int channels = 0;
  int height = 0;
  int width = 0;
  std::vector<float> data;  // channels * height * width, HWC

  FeatureMap() = default;
  FeatureMap(int c, int h, int w) : channels(c), height(h), width(w), data(static_cast<std::size_t>(c) * h * w, 0.f) {}
  FeatureMapView view() const { return {data.data(), channels, height, width}; }
  float* pixel(int x, int y) { return data.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
};

}  // namespace actformer::sampling

// Support-pixel reconstruction on arbitrary points and map shapes: the
// support set and every sample rebuilt from it, for points anywhere (also
// outside the map, non-finite or huge). Each sample must equal bilinear
// sampling of the same map at the same point.

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"

using namespace actformer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  sampling::FeatureGridShape shape{1 + data[0] % 64, 1 + data[1] % 64, 1 + data[2] % 16};
  std::vector<Eigen::Vector2d> points;
  for (std::size_t pos = 3; pos + 16 <= size && points.size() < 4096; pos += 16) {
    double u, v;
    std::memcpy(&u, data + pos, 8);
    std::memcpy(&v, data + pos + 8, 8);
    points.emplace_back(u, v);
  }
  const sampling::SupportPixels support(points, shape);
  const int channels = 2;
  sampling::FeatureMap map(channels, shape.height, shape.width);
  for (std::size_t i = 0; i < map.data.size(); ++i) map.data[i] = static_cast<float>(i % 97) - 48.f;
  std::vector<float> values;
  for (uint32_t pixel : support.pixels()) {
    if (pixel >= static_cast<uint32_t>(shape.width * shape.height)) std::abort();
    const float* src = map.view().pixel(static_cast<int>(pixel % shape.width), static_cast<int>(pixel / shape.width));
    values.insert(values.end(), src, src + channels);
  }
  auto sampler = sampling::BilinearSampler::create(map.view(), shape.stride);
  if (!sampler.is_ok()) std::abort();
  for (std::size_t i = 0; i < points.size(); ++i) {
    float rebuilt[channels], direct[channels];
    support.sample(i, values.data(), channels, rebuilt);
    sampler->sample(points[i].x(), points[i].y(), direct);
    for (int c = 0; c < channels; ++c) {
      if (std::isfinite(direct[c]) && std::abs(rebuilt[c] - direct[c]) > 1e-3f) std::abort();
    }
  }
  return 0;
}

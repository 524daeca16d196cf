#include "common/sampling/bilinear_sampler.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace actformer::sampling {

Result<BilinearSampler> BilinearSampler::create(const FeatureMapView& map, int stride) {
  if (stride <= 0) return Status::invalid_argument("feature stride must be positive, got " + std::to_string(stride));
  if (map.data == nullptr) return Status::invalid_argument("feature map has no data");
  if (map.channels <= 0 || map.width <= 0 || map.height <= 0) {
    return Status::invalid_argument("feature map must have positive size, got C=" + std::to_string(map.channels) +
                                    " H=" + std::to_string(map.height) + " W=" + std::to_string(map.width));
  }
  return BilinearSampler(map, stride);
}

BilinearTaps BilinearSampler::taps(double u, double v) const {
  return bilinear_taps(u, v, stride_, map_.width, map_.height);
}

BilinearTaps bilinear_taps(double u, double v, int stride, int width, int height) {
  BilinearTaps t;
  const double fx = u / stride - 0.5, fy = v / stride - 0.5;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return t;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const double ax = fx - x0, ay = fy - y0;
  // Clamp before the int cast so far-away points cannot overflow.
  const int ix = static_cast<int>(std::clamp(x0, -2.0, static_cast<double>(width)));
  const int iy = static_cast<int>(std::clamp(y0, -2.0, static_cast<double>(height)));
  const std::array<double, 4> weights = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  for (int k = 0; k < 4; ++k) {
    t.x[k] = ix + (k & 1);
    t.y[k] = iy + (k >> 1);
    t.inside[k] = t.x[k] >= 0 && t.x[k] < width && t.y[k] >= 0 && t.y[k] < height;
    t.weight[k] = t.inside[k] ? static_cast<float>(weights[k]) : 0.f;
  }
  return t;
}

void BilinearSampler::sample(double u, double v, float* out) const {
  const int c = map_.channels;
  std::fill(out, out + c, 0.f);
  const BilinearTaps t = taps(u, v);
  for (int k = 0; k < 4; ++k) {
    if (!t.inside[k] || t.weight[k] == 0.f) continue;
    const float* src = map_.pixel(t.x[k], t.y[k]);
    const float w = t.weight[k];
    for (int ch = 0; ch < c; ++ch) out[ch] += w * src[ch];
  }
}

}  // namespace actformer::sampling

#include "common/sampling/pillar_samples.h"

#include <algorithm>
#include <bit>
#include <string>

#include "common/sampling/bilinear_sampler.h"

namespace actformer::sampling {

PillarSamples project_pillars(const geometry::BevGridSpec& grid, const geometry::CameraProjector& projector,
                              const std::vector<uint32_t>& cells) {
  PillarSamples out;
  out.validity.assign((cells.size() * grid.n_ref + 7) / 8, 0);
  std::size_t bit = 0;
  for (uint32_t cell : cells) {
    for (int ref = 0; ref < grid.n_ref; ++ref, ++bit) {
      const geometry::ProjectedPoint p = projector.project(grid.pillar_point(static_cast<int>(cell), ref));
      if (!p.valid) continue;
      out.validity[bit / 8] |= static_cast<uint8_t>(1u << (bit % 8));
      out.points.emplace_back(p.u, p.v);
    }
  }
  return out;
}

Result<std::size_t> count_valid(const std::vector<uint8_t>& validity, std::size_t pairs) {
  if (validity.size() != (pairs + 7) / 8) {
    return Status::invalid_argument("validity bitmap has " + std::to_string(validity.size()) + " bytes for " +
                                    std::to_string(pairs) + " pairs");
  }
  std::size_t n = 0;
  for (uint8_t byte : validity) n += static_cast<std::size_t>(std::popcount(byte));
  if (pairs % 8 != 0 && !validity.empty() && (validity.back() >> (pairs % 8)) != 0) {
    return Status::invalid_argument("validity bitmap sets padding bits");
  }
  return n;
}

FeatureGridShape feature_grid_for(int image_width, int image_height, int stride) {
  return {(image_width + stride - 1) / stride, (image_height + stride - 1) / stride, stride};
}

SupportPixels::SupportPixels(const std::vector<Eigen::Vector2d>& points, const FeatureGridShape& shape) {
  std::vector<BilinearTaps> all;
  all.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    all.push_back(bilinear_taps(p.x(), p.y(), shape.stride, shape.width, shape.height));
    for (int k = 0; k < 4; ++k) {
      if (all.back().inside[k]) pixels_.push_back(static_cast<uint32_t>(all.back().y[k] * shape.width + all.back().x[k]));
    }
  }
  std::sort(pixels_.begin(), pixels_.end());
  pixels_.erase(std::unique(pixels_.begin(), pixels_.end()), pixels_.end());
  taps_.reserve(all.size());
  for (const BilinearTaps& t : all) {
    std::array<Tap, 4> taps{};
    for (int k = 0; k < 4; ++k) {
      if (!t.inside[k]) continue;
      const uint32_t pixel = static_cast<uint32_t>(t.y[k] * shape.width + t.x[k]);
      taps[k] = {static_cast<uint32_t>(std::lower_bound(pixels_.begin(), pixels_.end(), pixel) - pixels_.begin()),
                 t.weight[k]};
    }
    taps_.push_back(taps);
  }
}

void SupportPixels::sample(std::size_t point, const float* values, int channels, float* out) const {
  std::fill(out, out + channels, 0.f);
  for (const Tap& tap : taps_[point]) {
    if (tap.weight == 0.f) continue;
    const float* src = values + static_cast<std::size_t>(tap.index) * channels;
    for (int c = 0; c < channels; ++c) out[c] += tap.weight * src[c];
  }
}

}  // namespace actformer::sampling

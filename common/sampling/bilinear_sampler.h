#pragma once
// Bilinear sampling of a feature map at image-pixel coordinates with
// torch.nn.functional.grid_sample(align_corners=False, padding_mode='zeros')
// semantics (docs/CONVENTIONS.md): the image point (u, v) maps to the
// feature coordinate (u / stride - 0.5, v / stride - 0.5); the four
// neighbouring feature pixels are blended by their bilinear weights, and a
// neighbour outside the map contributes zero.

#include <array>

#include "common/core/status.h"
#include "common/sampling/feature_map.h"

namespace actformer::sampling {

// The four taps of one sample: feature pixels and weights. A tap outside
// the map has weight 0 (its coordinates are still reported).
struct BilinearTaps {
  std::array<int, 4> x{}, y{};
  std::array<float, 4> weight{};
  std::array<bool, 4> inside{};
};

// The taps for image point (u, v) on a width x height feature map of
// `stride` (stride > 0). Depends on geometry only, not on feature values.
BilinearTaps bilinear_taps(double u, double v, int stride, int width, int height);

class BilinearSampler {
 public:
  // Fails on a null or empty map, non-positive channel count or a
  // non-positive stride.
  static Result<BilinearSampler> create(const FeatureMapView& map, int stride);

  // Taps for the image point (u, v) in pixels. Non-finite input gives all-zero weights.
  BilinearTaps taps(double u, double v) const;
  // Writes map.channels floats to `out`.
  void sample(double u, double v, float* out) const;

  const FeatureMapView& map() const { return map_; }
  int stride() const { return stride_; }

 private:
  BilinearSampler(const FeatureMapView& map, int stride) : map_(map), stride_(stride) {}

  FeatureMapView map_;
  int stride_;
};

}  // namespace actformer::sampling

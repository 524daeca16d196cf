#pragma once
// Where the requested pillars land in one camera (both sides compute this
// identically, so no coordinates travel): the validity bitmap of the
// (cell, ref point) pairs in mask order (cell-major: bit i * n_ref + j, LSB
// first) and the image point of every valid pair, in the same order.
//
// The samples can travel either as one feature vector per valid point, or
// as the support pixels: the unique feature pixels inside the map that the
// points' bilinear taps touch, ascending by y * width + x. The receiver
// rebuilds identical samples from either (SupportPixels::sample).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/bev_grid.h"
#include "common/geometry/projection.h"

namespace actformer::sampling {

struct PillarSamples {
  std::vector<uint8_t> validity;        // ceil(cells * n_ref / 8) bytes
  std::vector<Eigen::Vector2d> points;  // image (u, v) of each valid pair
};

// `cells` ascending, each < grid.num_cells().
PillarSamples project_pillars(const geometry::BevGridSpec& grid, const geometry::CameraProjector& projector,
                              const std::vector<uint32_t>& cells);

// The number of set bits a validity bitmap of `pairs` pairs must have; an
// error if its length is wrong or padding bits are set.
Result<std::size_t> count_valid(const std::vector<uint8_t>& validity, std::size_t pairs);

struct FeatureGridShape {
  int width = 0, height = 0, stride = 1;
};

// Feature map size for an image: ceil(image / stride).
FeatureGridShape feature_grid_for(int image_width, int image_height, int stride);

class SupportPixels {
 public:
  // The support of `points` on `shape`.
  SupportPixels(const std::vector<Eigen::Vector2d>& points, const FeatureGridShape& shape);

  const std::vector<uint32_t>& pixels() const { return pixels_; }  // y * width + x, ascending
  // Sample point i from `values` (pixels().size() vectors of `channels`), into out[channels].
  void sample(std::size_t point, const float* values, int channels, float* out) const;

 private:
  struct Tap {
    uint32_t index;  // into pixels()
    float weight;
  };
  std::vector<uint32_t> pixels_;
  std::vector<std::array<Tap, 4>> taps_;  // per point; weight 0 for outside taps
};

}  // namespace actformer::sampling

#include "ego/psa_fusion.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace actformer::ego {
namespace {

using features::SemanticChannel;

// Accumulators per cell before normalisation.
struct Accumulator {
  std::array<float, features::kNumClasses> objectness{};
  Eigen::Vector2f center = Eigen::Vector2f::Zero();
  Eigen::Vector2f heading = Eigen::Vector2f::Zero();
  Eigen::Vector3f size = Eigen::Vector3f::Zero();
  float evidence = 0;  // sum of weight * attn * objectness
  float weight = 0;
};

}  // namespace

float FusedCell::total_objectness() const {
  float total = 0;
  for (float o : objectness) total += o;
  return total;
}

std::vector<std::vector<int>> PsaFusion::kept_counts() const {
  int cars = 0;
  for (const CameraSamples& c : cameras_) cars = std::max(cars, c.car + 1);
  std::vector<std::vector<int>> counts(cars, std::vector<int>(grid_.num_cells(), 0));
  for (const CameraSamples& c : cameras_) {
    for (uint32_t cell : c.cells) ++counts[c.car][cell];
  }
  return counts;
}

std::vector<FusedCell> PsaFusion::fuse() const {
  const auto counts = kept_counts();
  std::vector<Accumulator> acc(grid_.num_cells());
  const float inv_two_sigma2 = 1.f / (2.f * sigma_ * sigma_);
  for (const CameraSamples& cam : cameras_) {
    const Eigen::Matrix3f rotation = cam.ego_T_camera.topLeftCorner<3, 3>().cast<float>();
    const Eigen::Vector3f translation = cam.ego_T_camera.topRightCorner<3, 1>().cast<float>();
    std::size_t point = 0;
    for (std::size_t i = 0; i < cam.cells.size(); ++i) {
      const uint32_t cell = cam.cells[i];
      const float w = cam.scores[i] / static_cast<float>(counts[cam.car][cell]);
      const Eigen::Vector2f cell_xy(static_cast<float>(grid_.cell_center_x(static_cast<int>(cell % grid_.cols))),
                                    static_cast<float>(grid_.cell_center_y(static_cast<int>(cell / grid_.cols))));
      Accumulator& a = acc[cell];
      for (int j = 0; j < std::popcount(cam.ref_valid[i]); ++j, ++point) {
        const float* s = &cam.semantic[point * features::kSemanticChannels];
        a.weight += w;
        float o = 0;
        for (int c = 0; c < features::kNumClasses; ++c) o += std::max(0.f, s[c]);
        if (o < 0.05f) continue;
        const Eigen::Vector3f center_cam = Eigen::Vector3f(s[features::kCenterX], s[features::kCenterY], s[features::kCenterZ]) *
                                           (features::kPositionScale / o);
        const Eigen::Vector3f center = rotation * center_cam + translation;
        const float attn = std::exp(-(center.head<2>() - cell_xy).squaredNorm() * inv_two_sigma2);
        const float wa = w * attn;
        if (wa <= 0) continue;
        for (int c = 0; c < features::kNumClasses; ++c) a.objectness[c] += wa * std::max(0.f, s[c]);
        const Eigen::Vector3f heading =
            rotation * Eigen::Vector3f(s[features::kHeadingX], s[features::kHeadingY], s[features::kHeadingZ]);
        a.center += wa * o * center.head<2>();
        a.heading += wa * heading.head<2>();
        a.size += wa * Eigen::Vector3f(s[features::kLength], s[features::kWidth], s[features::kHeight]) * features::kSizeScale;
        a.evidence += wa * o;
      }
    }
  }
  std::vector<FusedCell> fused(grid_.num_cells());
  for (int q = 0; q < grid_.num_cells(); ++q) {
    const Accumulator& a = acc[q];
    FusedCell& f = fused[q];
    f.weight = a.weight;
    if (a.weight <= 0) continue;
    for (int c = 0; c < features::kNumClasses; ++c) f.objectness[c] = a.objectness[c] / a.weight;
    if (a.evidence > 0) {
      f.center = a.center / a.evidence;
      f.heading = a.heading / a.evidence;
      f.size = a.size / a.evidence;
    }
  }
  return fused;
}

}  // namespace actformer::ego

#include "ego/psa_fusion.h"

#include <algorithm>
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

float PsaFusion::range_confidence(double range_m) const {
  if (options_.rule != FusionRule::kEvidenceMean || options_.confident_range_m <= 0) return 1.f;
  const double r = range_m / options_.confident_range_m;
  return static_cast<float>(1.0 / (1.0 + r * r));
}

std::vector<FusedCell> PsaFusion::fuse() const {
  const auto counts = kept_counts();
  std::vector<Accumulator> acc(grid_.num_cells());
  const float inv_two_sigma2 = 1.f / (2.f * options_.attention_sigma_m * options_.attention_sigma_m);
  for (const CameraSamples& cam : cameras_) {
    const Eigen::Matrix3f rotation = cam.ego_T_camera.topLeftCorner<3, 3>().cast<float>();
    const Eigen::Vector3f translation = cam.ego_T_camera.topRightCorner<3, 1>().cast<float>();
    const geometry::Mat4 camera_T_ego = geometry::inverse_rigid(cam.ego_T_camera);
    std::size_t point = 0;
    for (std::size_t i = 0; i < cam.cells.size(); ++i) {
      const uint32_t cell = cam.cells[i];
      const float w = cam.scores[i] / static_cast<float>(counts[cam.car][cell]);
      const Eigen::Vector2f cell_xy(static_cast<float>(grid_.cell_center_x(static_cast<int>(cell % grid_.cols))),
                                    static_cast<float>(grid_.cell_center_y(static_cast<int>(cell / grid_.cols))));
      Accumulator& a = acc[cell];
      const float per_point = w / static_cast<float>(std::max(1, __builtin_popcount(cam.ref_valid[i])));
      for (int ref = 0; ref < grid_.n_ref; ++ref) {
        if (!(cam.ref_valid[i] >> ref & 1)) continue;
        const float* s = &cam.semantic[point++ * features::kSemanticChannels];
        // A sample that sees a surface well in front of the pillar point looks at
        // an occluder, not at this cell: it says nothing about the cell.
        const Eigen::Vector4d point_cam = camera_T_ego * grid_.pillar_point(static_cast<int>(cell), ref).homogeneous();
        const double point_depth = point_cam.z();
        const bool occluded = s[features::kSurfaceDepth] * features::kDepthScale < point_depth - options_.occlusion_margin_m;
        float o = 0;
        for (int c = 0; c < features::kNumClasses; ++c) o += std::max(0.f, s[c]);
        if (occluded && o < 0.05f) continue;
        const float point_weight = per_point * range_confidence(point_cam.head<3>().norm());
        a.weight += point_weight;
        if (o < 0.05f) continue;
        const Eigen::Vector3f center_cam = Eigen::Vector3f(s[features::kCenterX], s[features::kCenterY], s[features::kCenterZ]) *
                                           (features::kPositionScale / o);
        const Eigen::Vector3f center = rotation * center_cam + translation;
        const float attn = std::exp(-(center.head<2>() - cell_xy).squaredNorm() * inv_two_sigma2);
        const float wa = point_weight * attn;
        if (wa <= 0) continue;
        for (int c = 0; c < features::kNumClasses; ++c) a.objectness[c] += wa * std::max(0.f, s[c]);
        Eigen::Vector3f heading = rotation * Eigen::Vector3f(s[features::kHeadingX], s[features::kHeadingY], s[features::kHeadingZ]);
        if (cam.axial_heading && heading.head<2>().dot(a.heading) < 0) heading = -heading;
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
    f.objectness = a.objectness;
    if (options_.rule == FusionRule::kEvidenceMean) {
      for (float& o : f.objectness) o /= a.weight + options_.prior_weight;
    }
    if (a.evidence > 0) {
      f.center = a.center / a.evidence;
      f.heading = a.heading / a.evidence;
      f.size = a.size / a.evidence;
    }
  }
  return fused;
}

}  // namespace actformer::ego

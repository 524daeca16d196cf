#include "ego/detection_head.h"

#include <algorithm>
#include <cmath>

namespace actformer::ego {

bool within_own_footprint(const Eigen::Vector3f& center, const HeadOptions& options) {
  return options.own.contains(center.head<2>().cast<double>());
}

bool within_range(const geometry::BevGridSpec& grid, const Eigen::Vector3f& center) {
  return center.x() >= grid.x_min && center.x() <= grid.x_max && center.y() >= grid.y_min && center.y() <= grid.y_max;
}

namespace {

// The objectness-weighted mean of the decoded centres, over the 3 x 3
// cells round (h, w), of the cells whose centre lies within same_object_m
// of that cell's: one object's evidence spreads over neighbouring cells,
// each with its own estimate, and which of them peaks is chance.
Eigen::Vector2f box_centre(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused, int h, int w, float same_object_m) {
  const Eigen::Vector2f peak = fused[h * grid.cols + w].center;
  Eigen::Vector2f sum = Eigen::Vector2f::Zero();
  float total = 0;
  for (int hh = std::max(0, h - 1); hh <= std::min(grid.rows - 1, h + 1); ++hh) {
    for (int ww = std::max(0, w - 1); ww <= std::min(grid.cols - 1, w + 1); ++ww) {
      const FusedCell& cell = fused[hh * grid.cols + ww];
      const float o = cell.total_objectness();
      if (o <= 0 || (cell.center - peak).norm() > same_object_m) continue;
      sum += o * cell.center;
      total += o;
    }
  }
  return total > 0 ? Eigen::Vector2f(sum / total) : peak;
}

}  // namespace

std::vector<BevBox> detect(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused, const HeadOptions& options) {
  std::vector<BevBox> candidates;
  for (int h = 0; h < grid.rows; ++h) {
    for (int w = 0; w < grid.cols; ++w) {
      const FusedCell& cell = fused[h * grid.cols + w];
      const float score = cell.total_objectness();
      if (score < options.min_score) continue;
      bool peak = true;
      for (int dh = -1; dh <= 1 && peak; ++dh) {
        for (int dw = -1; dw <= 1; ++dw) {
          const int hh = h + dh, ww = w + dw;
          if ((dh || dw) && hh >= 0 && ww >= 0 && hh < grid.rows && ww < grid.cols &&
              fused[hh * grid.cols + ww].total_objectness() > score) {
            peak = false;
            break;
          }
        }
      }
      if (!peak || cell.size.minCoeff() <= 0.05f) continue;
      BevBox box;
      box.object_class = static_cast<int>(std::max_element(cell.objectness.begin(), cell.objectness.end()) - cell.objectness.begin());
      const Eigen::Vector2f centre = box_centre(grid, fused, h, w, options.same_object_m);
      box.center = {centre.x(), centre.y(), 0.5f * cell.size.z()};
      box.size = cell.size;
      box.yaw = std::atan2(cell.heading.y(), cell.heading.x());
      box.score = 1.f - std::exp(-score);  // monotone in the summed evidence, in (0, 1)
      if (!within_own_footprint(box.center, options) && within_range(grid, box.center)) candidates.push_back(box);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const BevBox& a, const BevBox& b) { return a.score > b.score; });
  std::vector<BevBox> kept;
  for (const BevBox& c : candidates) {
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const BevBox& k) {
      return k.object_class == c.object_class && bev_iou(k, c) > options.nms_iou;
    });
    if (!overlaps) kept.push_back(c);
  }
  return kept;
}

}  // namespace actformer::ego

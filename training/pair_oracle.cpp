#include "training/pair_oracle.h"

#include <algorithm>
#include <cmath>

#include "common/features/semantic_layout.h"

namespace actformer::training {
namespace {

bool covers(const ego::BevBox& box, const Eigen::Vector2f& point) {
  const Eigen::Vector2f d = point - box.center.head<2>();
  const float c = std::cos(box.yaw), s = std::sin(box.yaw);
  const float along = c * d.x() + s * d.y(), across = -s * d.x() + c * d.y();
  return std::abs(along) <= 0.5f * box.size.x() && std::abs(across) <= 0.5f * box.size.y();
}

int cell_of(const geometry::BevGridSpec& grid, const Eigen::Vector3f& p) {
  const int col = static_cast<int>(std::floor((p.x() - grid.x_min) / grid.dx()));
  const int row = static_cast<int>(std::floor((p.y() - grid.y_min) / grid.dy()));
  return col < 0 || col >= grid.cols || row < 0 || row >= grid.rows ? -1 : row * grid.cols + col;
}

}  // namespace

std::vector<CellTarget> cell_targets(const geometry::BevGridSpec& grid, const std::vector<ego::GroundTruthBox>& truth) {
  std::vector<CellTarget> targets(grid.num_cells());
  std::vector<float> best(grid.num_cells(), INFINITY);
  auto offer = [&](int cell, const ego::BevBox& box) {
    const Eigen::Vector2f centre(static_cast<float>(grid.cell_center_x(cell % grid.cols)),
                                 static_cast<float>(grid.cell_center_y(cell / grid.cols)));
    const float d = (centre - box.center.head<2>()).norm();
    if (d >= best[cell]) return;
    best[cell] = d;
    targets[cell] = {box.object_class, box.center.head<2>()};
  };
  for (const ego::GroundTruthBox& g : truth) {
    if (const int cell = cell_of(grid, g.box.center); cell >= 0) offer(cell, g.box);
    const float reach = 0.5f * g.box.size.head<2>().norm();
    for (int row = 0; row < grid.rows; ++row) {
      const float y = static_cast<float>(grid.cell_center_y(row));
      if (std::abs(y - g.box.center.y()) > reach) continue;
      for (int col = 0; col < grid.cols; ++col) {
        const Eigen::Vector2f centre(static_cast<float>(grid.cell_center_x(col)), y);
        if (covers(g.box, centre)) offer(row * grid.cols + col, g.box);
      }
    }
  }
  return targets;
}

float cell_error(const ego::FusedCell& cell, const CellTarget& target, float cell_size_m) {
  float error = 0;
  for (int k = 0; k < features::kNumClasses; ++k) {
    const float want = k == target.object_class ? 1.f : 0.f;
    const float diff = std::min(cell.objectness[k], 1.f) - want;
    error += diff * diff;
  }
  if (target.object_class >= 0) {
    const float objectness = std::min(cell.objectness[target.object_class], 1.f);
    const float miss = objectness > 0 ? std::min((cell.center - target.center).norm() / cell_size_m, 1.f) : 1.f;
    error += objectness * miss + (1.f - objectness);
  }
  return error;
}

std::vector<float> pair_gains(const std::vector<ego::FusedCell>& own, const std::vector<ego::FusedCell>& with,
                              const std::vector<CellTarget>& targets, const std::vector<uint32_t>& cells, float cell_size_m) {
  std::vector<float> gains;
  gains.reserve(cells.size());
  for (uint32_t c : cells) gains.push_back(cell_error(own[c], targets[c], cell_size_m) - cell_error(with[c], targets[c], cell_size_m));
  return gains;
}

}  // namespace actformer::training

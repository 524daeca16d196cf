#include "common/geometry/bev_grid.h"

#include <cmath>
#include <cstring>
#include <string>

namespace actformer::geometry {

Status BevGridSpec::validate() const {
  if (rows <= 0 || cols <= 0 || rows > kMaxGridSide || cols > kMaxGridSide) {
    return Status::invalid_argument("BEV grid must have positive size of at most " + std::to_string(kMaxGridSide) +
                                    " per side, got " + std::to_string(rows) + "x" + std::to_string(cols));
  }
  for (double bound : {x_min, x_max, y_min, y_max, z_min, z_max}) {
    if (!std::isfinite(bound)) return Status::invalid_argument("BEV grid bound is not finite");
  }
  if (!(x_min < x_max) || !(y_min < y_max)) return Status::invalid_argument("BEV grid needs x_min < x_max and y_min < y_max");
  if (!(z_max - z_min >= 1.0)) return Status::invalid_argument("BEV grid needs z_max - z_min >= 1 m for the pillar insets");
  if (n_ref < 1 || n_ref > kMaxRefPoints) {
    return Status::invalid_argument("BEV grid n_ref must be in [1, " + std::to_string(kMaxRefPoints) + "], got " +
                                    std::to_string(n_ref));
  }
  return Status::ok();
}

double BevGridSpec::pillar_height(int ref) const {
  const double lowest = z_min + 0.5;
  if (n_ref == 1) return lowest;
  const double highest = z_max - 0.5;
  return lowest + (highest - lowest) * ref / (n_ref - 1);
}

Eigen::Vector3d BevGridSpec::pillar_point(int cell, int ref) const {
  return {cell_center_x(cell % cols), cell_center_y(cell / cols), pillar_height(ref)};
}

uint64_t BevGridSpec::digest() const {
  // FNV-1a over the fields' bytes; doubles hashed by bit pattern.
  uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (int v : {rows, cols, n_ref}) mix(&v, sizeof v);
  for (double v : {x_min, x_max, y_min, y_max, z_min, z_max}) mix(&v, sizeof v);
  return hash;
}

}  // namespace actformer::geometry

#pragma once
// The ego's BEV query grid (docs/CONVENTIONS.md): rows x cols cells over
// [x_min, x_max] x [y_min, y_max] in the ego frame, query index h * cols + w,
// cell centre x = x_min + (w + 0.5) dx, y = y_min + (h + 0.5) dy. Each cell
// is a pillar of n_ref reference points at heights evenly spaced from
// z_min + 0.5 to z_max - 0.5 inclusive (BEVFormer's get_reference_points).

#include <cstdint>

#include <Eigen/Core>

#include "common/core/status.h"

namespace actformer::geometry {

// The most pillar points a query may have (a pillar's validity fits one byte).
inline constexpr int kMaxRefPoints = 8;
// The largest grid side accepted (keeps rows * cols far from overflow).
inline constexpr int kMaxGridSide = 4096;

struct BevGridSpec {
  int rows = 50;  // H
  int cols = 50;  // W
  double x_min = -51.2, x_max = 51.2;
  double y_min = -51.2, y_max = 51.2;
  double z_min = 0.0, z_max = 3.0;
  int n_ref = 4;

  // Ok iff 0 < rows, cols <= kMaxGridSide, all bounds finite, x_min < x_max, y_min < y_max,
  // z_max - z_min >= 1 (room for the 0.5 m insets) and 1 <= n_ref <= kMaxRefPoints.
  Status validate() const;

  int num_cells() const { return rows * cols; }
  double dx() const { return (x_max - x_min) / cols; }
  double dy() const { return (y_max - y_min) / rows; }
  double cell_center_x(int w) const { return x_min + (w + 0.5) * dx(); }
  double cell_center_y(int h) const { return y_min + (h + 0.5) * dy(); }
  double pillar_height(int ref) const;
  // Reference point `ref` of query `cell` (= h * cols + w), ego frame.
  Eigen::Vector3d pillar_point(int cell, int ref) const;
  // A stable 64-bit digest of every field, so peers can check they agree.
  uint64_t digest() const;
};

}  // namespace actformer::geometry

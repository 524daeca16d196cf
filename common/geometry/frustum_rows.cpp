#include "common/geometry/frustum_rows.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace actformer::geometry {
namespace {

// The frustum as five half-planes  a . p + b > 0  in ego coordinates: depth,
// then u > 0, u < width, v > 0, v < height (each multiplied by depth > 0).
struct HalfPlane {
  Eigen::Vector3d a;
  double b;
};

std::array<HalfPlane, 5> frustum_half_planes(const CameraProjector& projector) {
  const Mat4& m = projector.camera_T_ego();
  const PinholeCamera& cam = projector.camera();
  const Eigen::Vector4d row_x = m.row(0), row_y = m.row(1), row_z = m.row(2);
  const std::array<Eigen::Vector4d, 5> rows = {
      row_z - Eigen::Vector4d(0, 0, 0, kMinDepth),
      cam.fx * row_x + cam.cx * row_z,
      (cam.width - cam.cx) * row_z - cam.fx * row_x,
      cam.fy * row_y + cam.cy * row_z,
      (cam.height - cam.cy) * row_z - cam.fy * row_y,
  };
  std::array<HalfPlane, 5> planes;
  for (size_t i = 0; i < rows.size(); ++i) planes[i] = {rows[i].head<3>(), rows[i][3]};
  return planes;
}

}  // namespace

FrustumRows::FrustumRows(const BevGridSpec& grid, const CameraProjector& projector)
    : grid_(grid), x_min_(grid.x_min), inv_dx_(1.0 / grid.dx()) {
  const auto planes = frustum_half_planes(projector);
  // Bounds on |x|, |y| and |z| over the grid's points, for the slack.
  const double max_x = std::max(std::abs(grid.cell_center_x(0)), std::abs(grid.cell_center_x(grid.cols - 1)));
  const double max_y = std::max(std::abs(grid.cell_center_y(0)), std::abs(grid.cell_center_y(grid.rows - 1)));
  const double max_z = std::max(std::abs(grid.pillar_height(0)), std::abs(grid.pillar_height(grid.n_ref - 1)));
  for (int ref = 0; ref < grid.n_ref; ++ref) {
    const double z = grid.pillar_height(ref);
    for (int i = 0; i < kPlanes; ++i) {
      const HalfPlane& plane = planes[i];
      const double slack = 1e-9 * (plane.a.cwiseAbs().sum() * (2 * max_x + max_y + max_z) + std::abs(plane.b) + 1.0);
      for (const double signed_slack : {slack, -slack}) {
        // a_x x + a_y y + a_z z + b + signed_slack > 0
        const double constant = plane.a.z() * z + plane.b + signed_slack;
        const double ax = plane.a.x();
        AffineBound bound;
        if (ax == 0.0) bound = {AffineBound::kNoX, constant, plane.a.y()};
        else bound = {ax > 0 ? AffineBound::kLower : AffineBound::kUpper, -constant / ax, -plane.a.y() / ax};
        (signed_slack > 0 ? widened_ : narrowed_)[ref][i] = bound;
      }
    }
  }
}

bool FrustumRows::interval(const Bounds& bounds, double y, double& lo, double& hi) const {
  lo = -std::numeric_limits<double>::infinity();
  hi = std::numeric_limits<double>::infinity();
  for (const AffineBound& bound : bounds) {
    const double value = bound.at_y0 + bound.slope * y;
    switch (bound.kind) {
      case AffineBound::kLower: lo = std::max(lo, value); break;
      case AffineBound::kUpper: hi = std::min(hi, value); break;
      case AffineBound::kNoX:
        if (!(value > 0)) return false;
        break;
    }
  }
  return lo <= hi;
}

// Column w's centre sits at t = w on the scale t = (x - x_min) / dx - 0.5;
// the range is then cut to the grid's columns.
// A point the exact test decides lies at least a slack (~1e-9 of the
// magnitudes) away from the bound, far beyond t's rounding (~1e-16), so
// taking the columns from t without rechecking centres is safe: `maybe` may
// only gain a column whose point would be projected, `sure` only lose one.
// The column scale of x, kept within [-1, cols] so it converts to int.
double FrustumRows::column_scale(double x) const {
  return std::clamp((x - x_min_) * inv_dx_ - 0.5, -1.0, static_cast<double>(grid_.cols));
}

ColumnRange FrustumRows::maybe_columns(double lo, double hi) const {
  return {std::max(0, static_cast<int>(std::ceil(column_scale(lo)))),
          std::min(grid_.cols - 1, static_cast<int>(std::floor(column_scale(hi))))};
}

ColumnRange FrustumRows::sure_columns(double lo, double hi) const {
  return {std::max(0, static_cast<int>(std::floor(column_scale(lo))) + 1),
          std::min(grid_.cols - 1, static_cast<int>(std::ceil(column_scale(hi))) - 1)};
}

void FrustumRows::row_spans(int row, std::array<RowSpan, kMaxRefPoints>& spans) const {
  const double y = grid_.cell_center_y(row);
  for (int ref = 0; ref < grid_.n_ref; ++ref) {
    RowSpan& span = spans[ref];
    span = RowSpan{};
    double lo, hi;
    if (!interval(widened_[ref], y, lo, hi)) continue;
    span.maybe = maybe_columns(lo, hi);
    if (span.maybe.empty() || !interval(narrowed_[ref], y, lo, hi)) continue;
    span.sure = sure_columns(lo, hi);
  }
}

}  // namespace actformer::geometry

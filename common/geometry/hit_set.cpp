#include "common/geometry/hit_set.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace actformer::geometry {
namespace {

// The validity mask of one cell's pillar, by exact projection.
uint8_t pillar_validity(const BevGridSpec& grid, const CameraProjector& projector, int cell) {
  uint8_t mask = 0;
  for (int ref = 0; ref < grid.n_ref; ++ref) {
    if (projector.project(grid.pillar_point(cell, ref)).valid) mask |= static_cast<uint8_t>(1u << ref);
  }
  return mask;
}

void test_cell(const BevGridSpec& grid, const CameraProjector& projector, int cell, CameraHits& hits) {
  ++hits.cells_tested;
  if (const uint8_t mask = pillar_validity(grid, projector, cell)) {
    hits.cells.push_back(static_cast<uint32_t>(cell));
    hits.ref_valid.push_back(mask);
  }
}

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

// Interval of x (closed, possibly empty) on the line (., y, z) where every
// half-plane holds, widened (sign +1) or narrowed (sign -1) by a slack far
// above rounding: the widened one holds every point the exact test accepts,
// every point strictly inside the narrowed one the exact test accepts.
// Starts from [lo, hi].
bool row_interval(const std::array<HalfPlane, 5>& planes, double y, double z, double sign, double& lo, double& hi) {
  for (const HalfPlane& plane : planes) {
    const double constant = plane.a.y() * y + plane.a.z() * z + plane.b;
    const double scale = plane.a.cwiseAbs().sum() * (std::abs(lo) + std::abs(hi) + std::abs(y) + std::abs(z)) +
                         std::abs(plane.b) + 1.0;
    const double slack = sign * 1e-9 * scale;
    const double ax = plane.a.x();
    if (ax == 0.0) {
      if (constant <= -slack) return false;
      continue;
    }
    const double root = -(constant + slack) / ax;  // a_x x + constant > -slack
    if (ax > 0) lo = std::max(lo, root);
    else hi = std::min(hi, root);
    if (lo > hi) return false;
  }
  return true;
}

// One pillar height of one grid row, as column ranges (inclusive; empty
// when first > last): `sure` columns have their point strictly inside the
// narrowed interval (valid), `maybe` ones inside the widened interval (to
// project unless sure); the rest are invalid.
struct RowSpan {
  int maybe_first = 0, maybe_last = -1, sure_first = 0, sure_last = -1;
};

// The columns whose centre lies in (lo, hi) (open) or [lo, hi] (closed),
// found with the grid's own centre formula so the boundaries are exact.
void columns_within(const BevGridSpec& grid, double lo, double hi, bool open, int& first, int& last) {
  const auto inside_lo = [&](int w) { return open ? grid.cell_center_x(w) > lo : grid.cell_center_x(w) >= lo; };
  const auto inside_hi = [&](int w) { return open ? grid.cell_center_x(w) < hi : grid.cell_center_x(w) <= hi; };
  first = std::clamp(static_cast<int>(std::floor((lo - grid.x_min) / grid.dx() - 0.5)), 0, grid.cols - 1);
  while (first < grid.cols && !inside_lo(first)) ++first;
  while (first > 0 && inside_lo(first - 1)) --first;
  last = std::clamp(static_cast<int>(std::ceil((hi - grid.x_min) / grid.dx() - 0.5)), 0, grid.cols - 1);
  while (last >= 0 && !inside_hi(last)) --last;
  while (last + 1 < grid.cols && inside_hi(last + 1)) ++last;
}

// A cell's pillar: sure points are valid, points outside every range are
// not, the rest get the exact projection. Counts the cell as tested iff it
// needed one.
void decide_cell(const BevGridSpec& grid, const CameraProjector& projector, const std::array<RowSpan, kMaxRefPoints>& spans, int row,
                 int w, CameraHits& hits) {
  const int cell = row * grid.cols + w;
  uint8_t mask = 0;
  bool projected = false;
  for (int ref = 0; ref < grid.n_ref; ++ref) {
    const RowSpan& span = spans[ref];
    if (w >= span.sure_first && w <= span.sure_last) {
      mask |= static_cast<uint8_t>(1u << ref);
    } else if (w >= span.maybe_first && w <= span.maybe_last) {
      projected = true;
      if (projector.project(grid.pillar_point(cell, ref)).valid) mask |= static_cast<uint8_t>(1u << ref);
    }
  }
  hits.cells_tested += projected;
  if (mask) {
    hits.cells.push_back(static_cast<uint32_t>(cell));
    hits.ref_valid.push_back(mask);
  }
}

}  // namespace

std::size_t CameraHits::num_valid_points() const {
  std::size_t n = 0;
  for (uint8_t mask : ref_valid) n += static_cast<std::size_t>(std::popcount(mask));
  return n;
}

Result<CameraHits> compute_camera_hits_brute_force(const BevGridSpec& grid, const CameraProjector& projector) {
  if (Status s = grid.validate(); !s.is_ok()) return s;
  CameraHits hits;
  for (int cell = 0; cell < grid.num_cells(); ++cell) test_cell(grid, projector, cell, hits);
  return hits;
}

namespace {

// The raster; interior points decided by interval (`decide_interior`) or
// every footprint cell projected (the earlier raster, kept for the bench).
Result<CameraHits> raster(const BevGridSpec& grid, const CameraProjector& projector, bool decide_interior) {
  if (Status s = grid.validate(); !s.is_ok()) return s;
  const auto planes = frustum_half_planes(projector);
  const double first_x = grid.cell_center_x(0), last_x = grid.cell_center_x(grid.cols - 1);
  CameraHits hits;
  std::array<RowSpan, kMaxRefPoints> spans;
  for (int h = 0; h < grid.rows; ++h) {
    const double y = grid.cell_center_y(h);
    int w_begin = grid.cols, w_end = -1;  // hull of the maybe ranges over the pillar heights, inclusive
    for (int ref = 0; ref < grid.n_ref; ++ref) {
      RowSpan& span = spans[ref];
      span = RowSpan{};
      double lo = first_x, hi = last_x;
      if (!row_interval(planes, y, grid.pillar_height(ref), +1.0, lo, hi)) continue;
      columns_within(grid, lo, hi, false, span.maybe_first, span.maybe_last);
      double inner_lo = first_x, inner_hi = last_x;
      if (row_interval(planes, y, grid.pillar_height(ref), -1.0, inner_lo, inner_hi)) {
        columns_within(grid, inner_lo, inner_hi, true, span.sure_first, span.sure_last);
      }
      if (span.maybe_first > span.maybe_last) continue;
      w_begin = std::min(w_begin, span.maybe_first);
      w_end = std::max(w_end, span.maybe_last);
    }
    if (w_begin > w_end) continue;
    if (!decide_interior) {  // the earlier raster's one-cell margin
      for (int w = std::max(0, w_begin - 1); w <= std::min(grid.cols - 1, w_end + 1); ++w) test_cell(grid, projector, h * grid.cols + w, hits);
      continue;
    }
    for (int w = w_begin; w <= w_end; ++w) decide_cell(grid, projector, spans, h, w, hits);
  }
  return hits;
}

}  // namespace

Result<CameraHits> compute_camera_hits(const BevGridSpec& grid, const CameraProjector& projector) {
  return raster(grid, projector, true);
}

Result<CameraHits> compute_camera_hits_projecting_footprint(const BevGridSpec& grid, const CameraProjector& projector) {
  return raster(grid, projector, false);
}

}  // namespace actformer::geometry

#pragma once
// A camera's open frustum (depth > kMinDepth, 0 < u < width, 0 < v < height)
// met with the BEV grid's rows: on the line y = row centre, z = a pillar
// height, it is an interval of x. Each bound is affine in y, so a camera's
// bounds are set up once and each row costs a few multiply-adds.
//
// Two intervals per (row, pillar height), each padded by a slack far above
// rounding (1e-9 of the magnitudes involved, a constant per camera):
//  - widened: holds every point the exact projection test accepts;
//  - narrowed: every point strictly inside it the exact test accepts.
// Points between the two must be projected to be decided.

#include <array>

#include "common/geometry/bev_grid.h"
#include "common/geometry/projection.h"

namespace actformer::geometry {

// Columns [first, last] (inclusive; empty when first > last).
struct ColumnRange {
  int first = 0, last = -1;
  bool contains(int w) const { return w >= first && w <= last; }
  bool empty() const { return first > last; }
};

// One pillar height on one row: `sure` columns have their point valid,
// `maybe` ones (a superset) need projecting unless sure; others are invalid.
struct RowSpan {
  ColumnRange maybe, sure;
};

class FrustumRows {
 public:
  // The grid must be valid (checked by the caller).
  FrustumRows(const BevGridSpec& grid, const CameraProjector& projector);

  // The spans of every pillar height (0..n_ref-1) on grid row `row`.
  void row_spans(int row, std::array<RowSpan, kMaxRefPoints>& spans) const;

 private:
  // x > bound (lower) or x < bound (upper), bound = at_y0 + slope * y; a
  // plane with no x term holds iff at_y0 + slope * y > 0.
  struct AffineBound {
    enum Kind { kLower, kUpper, kNoX } kind;
    double at_y0, slope;
  };
  static constexpr int kPlanes = 5;
  using Bounds = std::array<AffineBound, kPlanes>;

  // The interval of x on one row (unbounded where no plane bounds it);
  // false if empty.
  bool interval(const Bounds& bounds, double y, double& lo, double& hi) const;
  // Columns that may hold a point of [lo, hi], and that surely lie in (lo, hi).
  ColumnRange maybe_columns(double lo, double hi) const;
  ColumnRange sure_columns(double lo, double hi) const;
  double column_scale(double x) const;

  const BevGridSpec& grid_;
  double x_min_, inv_dx_;
  std::array<Bounds, kMaxRefPoints> widened_{}, narrowed_{};
};

}  // namespace actformer::geometry

#include "common/geometry/hit_set.h"

#include "common/geometry/frustum_rows.h"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>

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

// The columns of one row where every pillar height's membership is the
// same: breakpoints of the spans' ranges, ascending, within [begin, end].
int segment_starts(const std::array<RowSpan, kMaxRefPoints>& spans, int n_ref, int begin, int end,
                   std::array<int, 4 * kMaxRefPoints + 2>& starts) {
  int n = 0;
  starts[n++] = begin;
  auto add = [&](int w) {
    if (w > begin && w <= end) starts[n++] = w;
  };
  for (int ref = 0; ref < n_ref; ++ref) {
    add(spans[ref].maybe.first);
    add(spans[ref].maybe.last + 1);
    add(spans[ref].sure.first);
    add(spans[ref].sure.last + 1);
  }
  std::sort(starts.begin(), starts.begin() + n);
  n = static_cast<int>(std::unique(starts.begin(), starts.begin() + n) - starts.begin());
  starts[n] = end + 1;
  return n;
}

// Columns [w_begin, w_end) of row `row`, where `sure` refs are valid and
// `unsure` refs are projected per cell.
void decide_segment(const BevGridSpec& grid, const CameraProjector& projector, int row, int w_begin, int w_end, uint8_t sure,
                    uint8_t unsure, CameraHits& hits) {
  if (!unsure) {  // every cell decided by interval: append the run whole
    const std::size_t at = hits.cells.size(), n = static_cast<std::size_t>(w_end - w_begin);
    hits.cells.resize(at + n);
    std::iota(hits.cells.begin() + at, hits.cells.end(), static_cast<uint32_t>(row * grid.cols + w_begin));
    hits.ref_valid.resize(at + n, sure);
    return;
  }
  for (int w = w_begin; w < w_end; ++w) {
    const int cell = row * grid.cols + w;
    uint8_t mask = sure;
    for (int ref = 0; unsure >> ref; ++ref) {
      if ((unsure >> ref & 1u) && projector.project(grid.pillar_point(cell, ref)).valid) mask |= static_cast<uint8_t>(1u << ref);
    }
    hits.cells_tested += unsure != 0;
    if (mask) {
      hits.cells.push_back(static_cast<uint32_t>(cell));
      hits.ref_valid.push_back(mask);
    }
  }
}

// One row: sure points are valid, points outside every range are not, the
// rest get the exact projection, a segment of equal membership at a time.
void decide_row(const BevGridSpec& grid, const CameraProjector& projector, const std::array<RowSpan, kMaxRefPoints>& spans, int row,
                int begin, int end, CameraHits& hits) {
  std::array<int, 4 * kMaxRefPoints + 2> starts;
  const int n = segment_starts(spans, grid.n_ref, begin, end, starts);
  for (int i = 0; i < n; ++i) {
    const int w = starts[i];
    uint8_t sure = 0, unsure = 0;
    for (int ref = 0; ref < grid.n_ref; ++ref) {
      if (spans[ref].sure.contains(w)) sure |= static_cast<uint8_t>(1u << ref);
      else if (spans[ref].maybe.contains(w)) unsure |= static_cast<uint8_t>(1u << ref);
    }
    if (sure || unsure) decide_segment(grid, projector, row, w, starts[i + 1], sure, unsure, hits);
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
  const FrustumRows frustum(grid, projector);
  CameraHits hits;
  std::array<RowSpan, kMaxRefPoints> spans;
  for (int h = 0; h < grid.rows; ++h) {
    int w_begin = grid.cols, w_end = -1;  // hull of the maybe ranges over the pillar heights, inclusive
    frustum.row_spans(h, spans);
    for (int ref = 0; ref < grid.n_ref; ++ref) {
      if (spans[ref].maybe.empty()) continue;
      w_begin = std::min(w_begin, spans[ref].maybe.first);
      w_end = std::max(w_end, spans[ref].maybe.last);
    }
    if (w_begin > w_end) continue;
    if (!decide_interior) {  // the earlier raster's one-cell margin
      for (int w = std::max(0, w_begin - 1); w <= std::min(grid.cols - 1, w_end + 1); ++w) test_cell(grid, projector, h * grid.cols + w, hits);
      continue;
    }
    decide_row(grid, projector, spans, h, w_begin, w_end, hits);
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

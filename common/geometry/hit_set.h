#pragma once
// R_hit per camera (docs/CONVENTIONS.md): the BEV queries with at least one
// valid pillar point in a camera, and which of their points are valid.
//
// compute_camera_hits rasterizes the camera's footprint row by row
// (FrustumRows: on each row's centre line and pillar height the frustum is
// an interval of x). A pillar point well inside it is valid and one outside
// it is not, without projecting; runs of columns decided alike are appended
// whole, and only points within a rounding slack of an edge get the exact
// projection test. The result is identical to
// compute_camera_hits_brute_force, which projects every point.

#include <cstdint>
#include <vector>

#include "common/geometry/bev_grid.h"
#include "common/geometry/projection.h"

namespace actformer::geometry {

struct CameraHits {
  std::vector<uint32_t> cells;     // query indices in R_hit, ascending
  std::vector<uint8_t> ref_valid;  // per entry of `cells`: bit j set iff ref point j is valid
  // Cells with at least one pillar point projected exactly (those near a
  // frustum edge; every cell for brute force).
  std::size_t cells_tested = 0;

  std::size_t num_valid_points() const;
  bool operator==(const CameraHits& other) const { return cells == other.cells && ref_valid == other.ref_valid; }
};

// The grid must be valid (BevGridSpec::validate); checked, error otherwise.
Result<CameraHits> compute_camera_hits(const BevGridSpec& grid, const CameraProjector& projector);
Result<CameraHits> compute_camera_hits_brute_force(const BevGridSpec& grid, const CameraProjector& projector);
// The same raster projecting every point of every footprint cell (the
// earlier method; bench_hit_set compares the three).
Result<CameraHits> compute_camera_hits_projecting_footprint(const BevGridSpec& grid, const CameraProjector& projector);

}  // namespace actformer::geometry

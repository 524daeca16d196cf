#pragma once
// R_hit per camera (docs/CONVENTIONS.md): the BEV queries with at least one
// valid pillar point in a camera, and which of their points are valid.
//
// compute_camera_hits rasterizes the camera's footprint (its open frustum
// cut by each pillar-height plane, a convex region, row by row over the
// grid) and runs the exact projection test only on cells inside it (plus a
// one-cell margin). The result is identical to compute_camera_hits_brute_force,
// which tests every cell.

#include <cstdint>
#include <vector>

#include "common/geometry/bev_grid.h"
#include "common/geometry/projection.h"

namespace actformer::geometry {

struct CameraHits {
  std::vector<uint32_t> cells;     // query indices in R_hit, ascending
  std::vector<uint8_t> ref_valid;  // per entry of `cells`: bit j set iff ref point j is valid
  // Cells whose projection was evaluated (the footprint; all cells for brute force).
  std::size_t cells_tested = 0;

  std::size_t num_valid_points() const;
  bool operator==(const CameraHits& other) const { return cells == other.cells && ref_valid == other.ref_valid; }
};

// The grid must be valid (BevGridSpec::validate); checked, error otherwise.
Result<CameraHits> compute_camera_hits(const BevGridSpec& grid, const CameraProjector& projector);
Result<CameraHits> compute_camera_hits_brute_force(const BevGridSpec& grid, const CameraProjector& projector);

}  // namespace actformer::geometry

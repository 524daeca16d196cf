#pragma once
// The ego's BEV maps as foxglove.Grid in the ego frame: the grid's corner
// at (x_min, y_min), columns along ego x, rows along ego y, one float32
// field per cell (little-endian, 4-byte cells):
//   fused_grid: "objectness", the fused total objectness (0 where nothing
//     was sampled);
//   interest_grid: "interest", the partner's interest I over its hit cells
//     (the maximum over its cameras; 0 outside R_hit).

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry/bev_grid.h"
#include "ego/psa_fusion.h"
#include "ego/selection.h"
#include "foxglove/Grid.pb.h"

namespace actformer::recording {

foxglove::Grid fused_grid(const geometry::BevGridSpec& grid, const std::vector<ego::FusedCell>& fused, const std::string& ego_frame_id,
                          uint64_t stamp_ns);
foxglove::Grid interest_grid(const geometry::BevGridSpec& grid, const std::vector<const ego::CameraSelection*>& cameras,
                             const std::string& ego_frame_id, uint64_t stamp_ns);

}  // namespace actformer::recording

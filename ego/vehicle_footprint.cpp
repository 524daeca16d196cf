#include "ego/vehicle_footprint.h"

#include <cmath>

namespace actformer::ego {

bool VehicleFootprint::contains(const Eigen::Vector2d& p) const {
  return !empty() && std::abs(p.x()) <= 0.5 * length_m && std::abs(p.y()) <= 0.5 * width_m;
}

void drop_cells_under(const geometry::BevGridSpec& grid, const geometry::Mat4& vehicle_T_ego, const VehicleFootprint& footprint,
                      geometry::CameraHits& hits) {
  if (footprint.empty()) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < hits.cells.size(); ++i) {
    const int cell = static_cast<int>(hits.cells[i]);
    const Eigen::Vector4d centre(grid.cell_center_x(cell % grid.cols), grid.cell_center_y(cell / grid.cols), 0, 1);
    if (footprint.contains((vehicle_T_ego * centre).head<2>())) continue;
    hits.cells[kept] = hits.cells[i];
    hits.ref_valid[kept] = hits.ref_valid[i];
    ++kept;
  }
  hits.cells.resize(kept);
  hits.ref_valid.resize(kept);
}

}  // namespace actformer::ego

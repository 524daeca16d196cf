#include "recording/run/bev_grids.h"

#include <algorithm>
#include <cstring>

#include "recording/run/foxglove_geometry.h"

namespace actformer::recording {
namespace {

foxglove::Grid float_grid(const geometry::BevGridSpec& grid, const std::vector<float>& cells, const std::string& field,
                          const std::string& frame_id, uint64_t stamp_ns) {
  foxglove::Grid g;
  set_timestamp(stamp_ns, *g.mutable_timestamp());
  g.set_frame_id(frame_id);
  set_pose(geometry::make_transform({grid.x_min, grid.y_min, 0.0}, 0.0), *g.mutable_pose());
  g.set_column_count(static_cast<uint32_t>(grid.cols));
  g.mutable_cell_size()->set_x(grid.dx());
  g.mutable_cell_size()->set_y(grid.dy());
  g.set_cell_stride(sizeof(float));
  g.set_row_stride(static_cast<uint32_t>(grid.cols * sizeof(float)));
  foxglove::PackedElementField* f = g.add_fields();
  f->set_name(field);
  f->set_offset(0);
  f->set_type(foxglove::PackedElementField::FLOAT32);
  std::string data(cells.size() * sizeof(float), '\0');
  std::memcpy(data.data(), cells.data(), data.size());  // cell q = h * cols + w: row h (y), column w (x)
  g.set_data(std::move(data));
  return g;
}

}  // namespace

foxglove::Grid fused_grid(const geometry::BevGridSpec& grid, const std::vector<ego::FusedCell>& fused, const std::string& ego_frame_id,
                          uint64_t stamp_ns) {
  std::vector<float> cells(grid.num_cells(), 0.f);
  for (int q = 0; q < grid.num_cells() && q < static_cast<int>(fused.size()); ++q) {
    if (fused[q].weight > 0) cells[q] = std::min(1.f, fused[q].total_objectness());
  }
  return float_grid(grid, cells, "objectness", ego_frame_id, stamp_ns);
}

foxglove::Grid interest_grid(const geometry::BevGridSpec& grid, const std::vector<const ego::CameraSelection*>& cameras,
                             const std::string& ego_frame_id, uint64_t stamp_ns) {
  std::vector<float> cells(grid.num_cells(), 0.f);
  for (const ego::CameraSelection* sel : cameras) {
    for (std::size_t i = 0; i < sel->hits.cells.size() && i < sel->scores.size(); ++i) {
      const uint32_t q = sel->hits.cells[i];
      if (q < cells.size()) cells[q] = std::max(cells[q], sel->scores[i]);
    }
  }
  return float_grid(grid, cells, "interest", ego_frame_id, stamp_ns);
}

}  // namespace actformer::recording

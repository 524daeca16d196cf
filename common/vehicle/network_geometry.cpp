#include "common/vehicle/network_geometry.h"

#include <algorithm>

#include "common/features/semantic_layout.h"

namespace actformer::vehicle {

std::vector<float> network_geometry(const geometry::PinholeCamera& camera, int w, int h, NetworkGeometry geometry) {
  const double sx = double(w) / std::max(camera.width, 1), sy = double(h) / std::max(camera.height, 1);
  const double fx = camera.fx * sx, fy = camera.fy * sy, cx = camera.cx * sx, cy = camera.cy * sy;
  const Eigen::Matrix3d rotation = camera.vehicle_T_camera.topLeftCorner<3, 3>();
  const double height = camera.vehicle_T_camera(2, 3);
  const std::size_t plane = static_cast<std::size_t>(w) * h;
  std::vector<float> planes(static_cast<std::size_t>(geometry.planes()) * plane);
  const std::size_t ground = geometry.rays ? 2 * plane : 0;
  const double max_depth = features::kMaxSurfaceDepth;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t at = static_cast<std::size_t>(y) * w + x;
      const Eigen::Vector3d ray((x + 0.5 - cx) / fx, (y + 0.5 - cy) / fy, 1.0);  // camera frame, z = 1
      if (geometry.rays) {
        planes[at] = static_cast<float>(ray.x());
        planes[plane + at] = static_cast<float>(ray.y());
      }
      if (geometry.ground_depth) {
        const double down = -(rotation * ray).z();  // vehicle-frame drop per unit of camera depth
        const double depth = down > height / max_depth ? height / down : max_depth;
        planes[ground + at] = static_cast<float>(std::clamp(depth, 0.0, max_depth) / features::kDepthScale);
      }
    }
  }
  return planes;
}

}  // namespace actformer::vehicle

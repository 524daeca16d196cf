#include "sim_harness/render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace actformer::sim {

Rasterizer::Rasterizer(const geometry::PinholeCamera& camera, CameraBuffers& buffers, const cv::Vec3b& background)
    : camera_(camera), buffers_(buffers) {
  buffers_.rgb.create(camera.height, camera.width, CV_8UC3);
  buffers_.depth.create(camera.height, camera.width, CV_32F);
  buffers_.instance.create(camera.height, camera.width, CV_32S);
  buffers_.rgb.setTo(background);
  buffers_.depth.setTo(std::numeric_limits<float>::infinity());
  buffers_.instance.setTo(kNoInstance);
}

void Rasterizer::draw(const std::array<Eigen::Vector3d, 3>& points, const cv::Vec3b& color, int32_t instance,
                      bool depth_test) {
  // Sutherland-Hodgman against z >= near: a triangle becomes 0, 3 or 4 vertices.
  std::array<Eigen::Vector3d, 4> clipped;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& p = points[i];
    const Eigen::Vector3d& q = points[(i + 1) % 3];
    const bool p_in = p.z() >= kNearPlane, q_in = q.z() >= kNearPlane;
    if (p_in) clipped[n++] = p;
    if (p_in != q_in) clipped[n++] = p + (q - p) * ((kNearPlane - p.z()) / (q.z() - p.z()));
  }
  if (n < 3) return;
  std::array<ScreenVertex, 4> screen;
  for (int i = 0; i < n; ++i) {
    const double inv_z = 1.0 / clipped[i].z();
    screen[i] = {camera_.fx * clipped[i].x() * inv_z + camera_.cx, camera_.fy * clipped[i].y() * inv_z + camera_.cy, inv_z};
  }
  fill(screen[0], screen[1], screen[2], color, instance, depth_test);
  if (n == 4) fill(screen[0], screen[2], screen[3], color, instance, depth_test);
}

void Rasterizer::fill(const ScreenVertex& a, const ScreenVertex& b0, const ScreenVertex& c0, const cv::Vec3b& color,
                      int32_t instance, bool depth_test) {
  double area = (b0.x - a.x) * (c0.y - a.y) - (c0.x - a.x) * (b0.y - a.y);
  if (!(std::abs(area) > 1e-12)) return;
  const ScreenVertex& b = area > 0 ? b0 : c0;
  const ScreenVertex& c = area > 0 ? c0 : b0;
  area = std::abs(area);
  const std::array<const ScreenVertex*, 3> v = {&a, &b, &c};

  const double iz_dx = ((b.inv_z - a.inv_z) * (c.y - a.y) - (c.inv_z - a.inv_z) * (b.y - a.y)) / area;
  const double iz_dy = ((c.inv_z - a.inv_z) * (b.x - a.x) - (b.inv_z - a.inv_z) * (c.x - a.x)) / area;

  const double min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  const int y_begin = std::max(0, static_cast<int>(std::ceil(std::max(min_y - 0.5, -1.0))));
  const int y_end = std::min(camera_.height - 1, static_cast<int>(std::floor(std::min(max_y - 0.5, 1e9))));
  for (int py = y_begin; py <= y_end; ++py) {
    const double y = py + 0.5;
    double x_lo = -0.5, x_hi = camera_.width - 0.5;  // pixel centres 0 .. width - 1
    bool empty = false;
    for (int e = 0; e < 3 && !empty; ++e) {
      const ScreenVertex& p = *v[e];
      const ScreenVertex& q = *v[(e + 1) % 3];
      // Inside iff (q.x - p.x)(y - p.y) - (q.y - p.y)(x - p.x) >= 0, i.e. A x + B >= 0.
      const double slope = -(q.y - p.y);
      const double offset = (q.x - p.x) * (y - p.y) + (q.y - p.y) * p.x;
      if (slope == 0) {
        empty = offset < 0;
      } else if (slope > 0) {
        x_lo = std::max(x_lo, -offset / slope);
      } else {
        x_hi = std::min(x_hi, -offset / slope);
      }
    }
    if (empty || x_lo > x_hi) continue;
    const int x_begin = std::max(0, static_cast<int>(std::ceil(x_lo - 0.5)));
    const int x_end = std::min(camera_.width - 1, static_cast<int>(std::floor(x_hi - 0.5)));
    if (x_begin > x_end) continue;
    auto* rgb = buffers_.rgb.ptr<cv::Vec3b>(py);
    auto* depth = buffers_.depth.ptr<float>(py);
    auto* ids = buffers_.instance.ptr<int32_t>(py);
    double inv_z = a.inv_z + iz_dx * (x_begin + 0.5 - a.x) + iz_dy * (y - a.y);
    for (int px = x_begin; px <= x_end; ++px, inv_z += iz_dx) {
      const float z = static_cast<float>(1.0 / inv_z);
      if (depth_test && !(z < depth[px])) continue;
      depth[px] = z;
      rgb[px] = color;
      ids[px] = instance;
    }
  }
}

}  // namespace actformer::sim

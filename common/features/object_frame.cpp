#include "common/features/object_frame.h"

#include <cmath>

#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The ray's yaw about the camera's y axis: the angle of (u, 1) from z towards x.
double ray_yaw(double u) { return std::atan(u); }

}  // namespace

void camera_to_ray_frame(float* s, double u, double v) {
  s[kCenterX] = static_cast<float>(s[kCenterX] - s[kCenterZ] * u);
  s[kCenterY] = static_cast<float>(s[kCenterY] - s[kCenterZ] * v);
  const double length = std::hypot(s[kHeadingX], s[kHeadingZ]);
  const double a = std::atan2(s[kHeadingX], s[kHeadingZ]) - ray_yaw(u);
  s[kHeadingX] = static_cast<float>(length * std::sin(2 * a));
  s[kHeadingZ] = static_cast<float>(length * std::cos(2 * a));
}

void ray_to_camera_frame(float* s, double u, double v) {
  s[kCenterX] = static_cast<float>(s[kCenterX] + s[kCenterZ] * u);
  s[kCenterY] = static_cast<float>(s[kCenterY] + s[kCenterZ] * v);
  const double length = std::hypot(s[kHeadingX], s[kHeadingZ]);
  double a = 0.5 * std::atan2(s[kHeadingX], s[kHeadingZ]);  // [-pi/2, pi/2]
  if (a < 0) a += kPi;
  const double yaw = a + ray_yaw(u);
  s[kHeadingX] = static_cast<float>(length * std::sin(yaw));
  s[kHeadingZ] = static_cast<float>(length * std::cos(yaw));
}

Eigen::Vector2d ray_of(const geometry::PinholeCamera& camera, const Eigen::Vector2d& pixel) {
  return {(pixel.x() - camera.cx) / camera.fx, (pixel.y() - camera.cy) / camera.fy};
}

void to_camera_frame(config::ObjectFrame frame, const geometry::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& points,
                     std::vector<float>& semantic) {
  if (frame != config::OBJECT_FRAME_RAY) return;
  for (std::size_t p = 0; p < points.size() && (p + 1) * kSemanticChannels <= semantic.size(); ++p) {
    const Eigen::Vector2d ray = ray_of(camera, points[p]);
    ray_to_camera_frame(&semantic[p * kSemanticChannels], ray.x(), ray.y());
  }
}

}  // namespace actformer::features

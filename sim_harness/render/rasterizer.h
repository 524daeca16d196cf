#pragma once
// A z-buffer triangle rasterizer over CameraBuffers. Triangles are given in
// the camera frame (OpenCV: z forward); they are clipped against the near
// plane, projected with the pinhole intrinsics and filled span by span.
// A pixel is covered iff its centre (x + 0.5, y + 0.5) is inside or on the
// triangle. Depth is interpolated as 1/z (exact for planar triangles).

#include <array>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/geometry/pinhole_camera.h"
#include "sim_harness/render/camera_buffers.h"

namespace actformer::sim {

class Rasterizer {
 public:
  static constexpr double kNearPlane = 0.05;  // metres

  // Allocates (or reuses) and clears `buffers` to the camera's size.
  Rasterizer(const geometry::PinholeCamera& camera, CameraBuffers& buffers, const cv::Vec3b& background);

  // depth_test false: paint unconditionally (the ground, in painter's order).
  void draw(const std::array<Eigen::Vector3d, 3>& camera_points, const cv::Vec3b& color, int32_t instance,
            bool depth_test);

 private:
  struct ScreenVertex {
    double x, y, inv_z;
  };
  void fill(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, const cv::Vec3b& color,
            int32_t instance, bool depth_test);

  geometry::PinholeCamera camera_;
  CameraBuffers& buffers_;
};

}  // namespace actformer::sim

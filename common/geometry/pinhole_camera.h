#pragma once
// A distortion-free pinhole camera mounted on a vehicle. Camera frame is
// OpenCV's: x right, y down, z forward. Pixel u = fx * x / z + cx.

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::geometry {

struct PinholeCamera {
  int width = 0;   // pixels
  int height = 0;  // pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Mat4 vehicle_T_camera = Mat4::Identity();

  // Ok iff the image size is positive, focal lengths are positive and
  // finite, the principal point is finite and the mount is rigid.
  Status validate() const;
  Eigen::Matrix3d intrinsics() const;
};

// The rotation from the vehicle frame (x fwd, y left, z up) to a camera
// looking along the vehicle's +x: camera x = -vehicle y, y = -vehicle z, z = vehicle x.
Eigen::Matrix3d vehicle_R_camera_forward();

// A camera at `position` (vehicle frame), looking along vehicle yaw `yaw`
// (0 = forward, +pi/2 = left) and pitched down by `pitch_down` radians.
Mat4 camera_mount(const Eigen::Vector3d& position, double yaw, double pitch_down = 0.0);

// fx for a horizontal field of view (radians) across `width` pixels.
double focal_for_fov(double horizontal_fov, int width);

}  // namespace actformer::geometry

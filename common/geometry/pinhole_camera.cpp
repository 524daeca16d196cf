#include "common/geometry/pinhole_camera.h"

#include <cmath>
#include <string>

namespace actformer::geometry {

Status PinholeCamera::validate() const {
  if (width <= 0 || height <= 0) {
    return Status::invalid_argument("camera image size must be positive, got " + std::to_string(width) + "x" +
                                    std::to_string(height));
  }
  if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0 || fy <= 0) {
    return Status::invalid_argument("camera focal lengths must be positive and finite");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) return Status::invalid_argument("camera principal point is not finite");
  return validate_rigid_transform(vehicle_T_camera, "vehicle_T_camera");
}

Eigen::Matrix3d PinholeCamera::intrinsics() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Matrix3d vehicle_R_camera_forward() {
  Eigen::Matrix3d r;
  // Columns are the camera axes expressed in the vehicle frame.
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return r;
}

Mat4 camera_mount(const Eigen::Vector3d& position, double yaw, double pitch_down) {
  Mat4 mount = Mat4::Identity();
  const Eigen::Matrix3d heading = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()))
                                      .toRotationMatrix();
  mount.topLeftCorner<3, 3>() = heading * vehicle_R_camera_forward();
  mount.topRightCorner<3, 1>() = position;
  return mount;
}

double focal_for_fov(double horizontal_fov, int width) { return 0.5 * width / std::tan(0.5 * horizontal_fov); }

}  // namespace actformer::geometry

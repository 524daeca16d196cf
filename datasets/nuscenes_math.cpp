#include "datasets/nuscenes_math.h"

#include <cmath>

#include <Eigen/Geometry>

namespace actformer::datasets {

Result<Eigen::Matrix3d> rotation_of_wxyz(const std::array<double, 4>& wxyz, const std::string& what) {
  for (double v : wxyz) {
    if (!std::isfinite(v)) return Status::invalid_argument(what + ": quaternion entries must be finite");
  }
  const double norm = std::sqrt(wxyz[0] * wxyz[0] + wxyz[1] * wxyz[1] + wxyz[2] * wxyz[2] + wxyz[3] * wxyz[3]);
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    return Status::invalid_argument(what + ": not a unit quaternion (w, x, y, z), its norm is " + std::to_string(norm));
  }
  // Eigen's constructor takes w first (its coeffs() are x, y, z, w).
  const Eigen::Quaterniond q(wxyz[0] / norm, wxyz[1] / norm, wxyz[2] / norm, wxyz[3] / norm);
  return Eigen::Matrix3d(q.toRotationMatrix());
}

std::array<double, 4> wxyz_of_rotation(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return {q.w(), q.x(), q.y(), q.z()};
}

geometry::Mat4 pose_of(const Eigen::Vector3d& translation, const Eigen::Matrix3d& rotation) {
  geometry::Mat4 pose = geometry::Mat4::Identity();
  pose.topLeftCorner<3, 3>() = rotation;
  pose.topRightCorner<3, 1>() = translation;
  return pose;
}

double yaw_of(const Eigen::Matrix3d& rotation) { return std::atan2(rotation(1, 0), rotation(0, 0)); }

}  // namespace actformer::datasets

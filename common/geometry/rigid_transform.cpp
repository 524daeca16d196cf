#include "common/geometry/rigid_transform.h"

#include <cmath>
#include <string>

namespace actformer::geometry {

Status validate_rigid_transform(const Mat4& transform, std::string_view what) {
  const std::string name(what);
  if (!transform.allFinite()) return Status::invalid_argument(name + " has a non-finite entry");
  const Eigen::RowVector4d last_row = transform.row(3);
  if (last_row != Eigen::RowVector4d(0, 0, 0, 1)) {
    return Status::invalid_argument(name + " last row is not (0 0 0 1)");
  }
  const Eigen::Matrix3d rotation = transform.topLeftCorner<3, 3>();
  const double orthonormal_error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormal_error > 1e-6) {
    return Status::invalid_argument(name + " rotation is not orthonormal (error " + std::to_string(orthonormal_error) + ")");
  }
  if (rotation.determinant() < 0) return Status::invalid_argument(name + " rotation is a reflection (det < 0)");
  return Status::ok();
}

Mat4 inverse_rigid(const Mat4& transform) {
  Mat4 inverse = Mat4::Identity();
  const Eigen::Matrix3d rotation_t = transform.topLeftCorner<3, 3>().transpose();
  inverse.topLeftCorner<3, 3>() = rotation_t;
  inverse.topRightCorner<3, 1>() = -rotation_t * transform.topRightCorner<3, 1>();
  return inverse;
}

Mat4 from_row_major(const std::array<double, 16>& values) {
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values.data());
}

std::array<double, 16> to_row_major(const Mat4& transform) {
  std::array<double, 16> values{};
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values.data()) = transform;
  return values;
}

Mat4 make_transform(const Eigen::Vector3d& translation, double yaw, double pitch, double roll) {
  Mat4 transform = Mat4::Identity();
  transform.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
  transform.topRightCorner<3, 1>() = translation;
  return transform;
}

}  // namespace actformer::geometry

#pragma once
// Rigid transforms as 4x4 homogeneous doubles (docs/CONVENTIONS.md).
// a_T_b maps points expressed in frame b into frame a; compose as
// a_T_c = a_T_b * b_T_c.

#include <array>
#include <string_view>

#include <Eigen/Geometry>

#include "common/core/status.h"

namespace actformer::geometry {

using Mat4 = Eigen::Matrix4d;

// Ok iff every entry is finite, the last row is (0 0 0 1) and the upper-left
// 3x3 block is a rotation (orthonormal within 1e-6, determinant +1).
// `what` names the transform in the error message ("world_T_ego").
Status validate_rigid_transform(const Mat4& transform, std::string_view what);

// Inverse of a rigid transform: (R, t) -> (R^T, -R^T t). Exact for rigid
// input; meaningless otherwise (validate first).
Mat4 inverse_rigid(const Mat4& transform);

// Conversions to the row-major layout used on the wire (msg::Mat4).
Mat4 from_row_major(const std::array<double, 16>& values);
std::array<double, 16> to_row_major(const Mat4& transform);

// A transform from a translation and intrinsic z-y-x (yaw, pitch, roll) angles in radians.
Mat4 make_transform(const Eigen::Vector3d& translation, double yaw, double pitch = 0.0, double roll = 0.0);

}  // namespace actformer::geometry

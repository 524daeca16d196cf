#pragma once
// nuScenes' geometry (V2X-Sim uses it unchanged): a rotation is a unit
// quaternion stored w, x, y, z; a pose is translation + rotation and maps
// its own frame into the parent one (calibrated_sensor: sensor -> ego,
// ego_pose: ego -> global). The nuScenes frames are the project's: global
// right-handed with z up, ego x forward, y left, z up, cameras x right,
// y down, z forward, so a pose converts to a Mat4 without any axis change.

#include <array>
#include <string>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::datasets {

// How far a stored quaternion's norm may be from 1 (the tables round to
// about 1e-8; a larger error is a broken file, not rounding).
inline constexpr double kQuaternionNormTolerance = 1e-4;

// The rotation of quaternion (w, x, y, z); invalid_argument naming `what`
// when an entry is not finite or the norm is off 1 by more than the tolerance.
Result<Eigen::Matrix3d> rotation_of_wxyz(const std::array<double, 4>& wxyz, const std::string& what);
// The quaternion (w, x, y, z), w >= 0, of a rotation matrix.
std::array<double, 4> wxyz_of_rotation(const Eigen::Matrix3d& rotation);
// a_T_b from b's translation and rotation in a.
geometry::Mat4 pose_of(const Eigen::Vector3d& translation, const Eigen::Matrix3d& rotation);
// The yaw about z of a rotation (the heading of its x axis in the xy plane).
double yaw_of(const Eigen::Matrix3d& rotation);

}  // namespace actformer::datasets

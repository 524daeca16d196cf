#pragma once
// OPV2V's geometry: CARLA's left-handed world (x forward, y right, z up),
// poses as [x, y, z, roll, yaw, pitch] with the angles in degrees, turned
// into a matrix as OpenCDA's and OpenCOOD's x_to_world do, and UE4 camera
// axes (x forward, y right, z up; a point (x, y, z) is (y, -z, x) in an
// OpenCV camera). And the change to the project's conventions: flipping y
// (S = diag(1, -1, 1)) turns CARLA's world and vehicle frames into
// right-handed ones (x forward, y left, z up).

#include <array>
#include <string>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::datasets {

// [x, y, z, roll, yaw, pitch]: metres and degrees, CARLA's order.
using CarlaPose = std::array<double, 6>;

// The frame-to-world matrix of a CARLA pose, in CARLA's coordinates
// (rotation Rz(yaw) * Ry(pitch) * Rx(roll) with CARLA's signs).
geometry::Mat4 carla_x_to_world(const CarlaPose& pose);
// The CARLA pose of such a matrix (pitch in [-90, 90] degrees).
CarlaPose carla_pose_of(const geometry::Mat4& carla_matrix);

// a_T_b between two frames both given in CARLA's axes, as the same
// transform between their right-handed twins (x forward, y left, z up): S M S.
geometry::Mat4 project_of_carla(const geometry::Mat4& carla_a_T_b);
// The inverse change: S M S again.
geometry::Mat4 carla_of_project(const geometry::Mat4& project_a_T_b);

// The rotation taking UE4 camera coordinates to OpenCV ones: (x, y, z) -> (y, -z, x).
Eigen::Matrix3d opencv_R_ue();
// vehicle_T_camera (project vehicle frame, OpenCV camera) of a camera whose
// UE4 frame is at carla_vehicle_T_ue_camera (CARLA vehicle frame).
geometry::Mat4 project_mount_of_carla(const geometry::Mat4& carla_vehicle_T_ue_camera);
// The inverse: the CARLA-frame matrix of a project camera mount or camera pose.
geometry::Mat4 carla_of_project_camera(const geometry::Mat4& project_parent_T_opencv_camera);

}  // namespace actformer::datasets

#include "datasets/carla_math.h"

#include <algorithm>
#include <cmath>

namespace actformer::datasets {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }
double degrees(double radians) { return radians * 180.0 / kPi; }

geometry::Mat4 flip_y() {
  geometry::Mat4 s = geometry::Mat4::Identity();
  s(1, 1) = -1.0;
  return s;
}

geometry::Mat4 homogeneous(const Eigen::Matrix3d& rotation) {
  geometry::Mat4 m = geometry::Mat4::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  return m;
}

}  // namespace

geometry::Mat4 carla_x_to_world(const CarlaPose& pose) {
  const double cy = std::cos(radians(pose[4])), sy = std::sin(radians(pose[4]));
  const double cr = std::cos(radians(pose[3])), sr = std::sin(radians(pose[3]));
  const double cp = std::cos(radians(pose[5])), sp = std::sin(radians(pose[5]));
  geometry::Mat4 m = geometry::Mat4::Identity();
  m(0, 3) = pose[0];
  m(1, 3) = pose[1];
  m(2, 3) = pose[2];
  m(0, 0) = cp * cy;
  m(0, 1) = cy * sp * sr - sy * cr;
  m(0, 2) = -cy * sp * cr - sy * sr;
  m(1, 0) = sy * cp;
  m(1, 1) = sy * sp * sr + cy * cr;
  m(1, 2) = -sy * sp * cr + cy * sr;
  m(2, 0) = sp;
  m(2, 1) = -cp * sr;
  m(2, 2) = cp * cr;
  return m;
}

CarlaPose carla_pose_of(const geometry::Mat4& m) {
  const double pitch = std::asin(std::clamp(m(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(m(1, 0), m(0, 0));
  const double roll = std::atan2(-m(2, 1), m(2, 2));
  return {m(0, 3), m(1, 3), m(2, 3), degrees(roll), degrees(yaw), degrees(pitch)};
}

geometry::Mat4 project_of_carla(const geometry::Mat4& carla_a_T_b) { return flip_y() * carla_a_T_b * flip_y(); }
geometry::Mat4 carla_of_project(const geometry::Mat4& project_a_T_b) { return flip_y() * project_a_T_b * flip_y(); }

Eigen::Matrix3d opencv_R_ue() {
  Eigen::Matrix3d r;
  r << 0, 1, 0,  //
      0, 0, -1,  //
      1, 0, 0;
  return r;
}

geometry::Mat4 project_mount_of_carla(const geometry::Mat4& carla_vehicle_T_ue_camera) {
  return flip_y() * carla_vehicle_T_ue_camera * homogeneous(opencv_R_ue().transpose());
}

geometry::Mat4 carla_of_project_camera(const geometry::Mat4& project_parent_T_opencv_camera) {
  return flip_y() * project_parent_T_opencv_camera * homogeneous(opencv_R_ue());
}

}  // namespace actformer::datasets

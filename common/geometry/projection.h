#pragma once
// Projection of ego-frame points into one camera of one car (docs/CONVENTIONS.md).
// Both ego and partner build a CameraProjector from the same
// inputs and get bit-identical results:
//   camera_T_ego = inverse(vehicle_T_camera) * (inverse(world_T_vehicle) * world_T_ego)
// A projected point is valid iff depth > 1e-5 and 0 < u < width and
// 0 < v < height (strict, as BEVFormer's point_sampling).

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/geometry/pinhole_camera.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::geometry {

inline constexpr double kMinDepth = 1e-5;

struct ProjectedPoint {
  double u = 0, v = 0;  // pixels
  double depth = 0;     // camera z, metres
  bool valid = false;
};

// The validity rule above, on its own.
inline bool is_valid_projection(double u, double v, double depth, int width, int height) {
  return depth > kMinDepth && u > 0 && u < width && v > 0 && v < height;
}

class CameraProjector {
 public:
  // Fails with a message naming the bad input if the camera or either pose
  // is invalid (non-finite, not rigid).
  static Result<CameraProjector> create(const PinholeCamera& camera, const Mat4& world_T_vehicle,
                                        const Mat4& world_T_ego);

  ProjectedPoint project(const Eigen::Vector3d& point_ego) const {
    const Eigen::Vector3d p = camera_T_ego_.topLeftCorner<3, 3>() * point_ego + camera_T_ego_.topRightCorner<3, 1>();
    ProjectedPoint out;
    out.depth = p.z();
    if (!(p.z() > kMinDepth)) return out;  // also rejects NaN
    out.u = camera_.fx * p.x() / p.z() + camera_.cx;
    out.v = camera_.fy * p.y() / p.z() + camera_.cy;
    out.valid = is_valid_projection(out.u, out.v, out.depth, camera_.width, camera_.height);
    return out;
  }

  const Mat4& camera_T_ego() const { return camera_T_ego_; }
  const PinholeCamera& camera() const { return camera_; }

 private:
  CameraProjector(const PinholeCamera& camera, const Mat4& camera_T_ego) : camera_(camera), camera_T_ego_(camera_T_ego) {}

  PinholeCamera camera_;
  Mat4 camera_T_ego_;
};

}  // namespace actformer::geometry

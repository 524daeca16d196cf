#include "common/geometry/projection.h"

namespace actformer::geometry {

Result<CameraProjector> CameraProjector::create(const PinholeCamera& camera, const Mat4& world_T_vehicle,
                                                const Mat4& world_T_ego) {
  if (Status s = camera.validate(); !s.is_ok()) return s;
  if (Status s = validate_rigid_transform(world_T_vehicle, "world_T_vehicle"); !s.is_ok()) return s;
  if (Status s = validate_rigid_transform(world_T_ego, "world_T_ego"); !s.is_ok()) return s;
  const Mat4 vehicle_T_ego = inverse_rigid(world_T_vehicle) * world_T_ego;
  return CameraProjector(camera, inverse_rigid(camera.vehicle_T_camera) * vehicle_T_ego);
}

}  // namespace actformer::geometry

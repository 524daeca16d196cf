#pragma once
// The ground a vehicle stands on, as the ego assumes it for every car (the
// wire carries poses, not sizes): a length x width rectangle centred on the
// vehicle frame's origin (under the vehicle centre), length along x. Two
// rules rest on it:
//  - the ego is not an object of its own scene (detection_head.h);
//  - a camera does not see the car it rides on (score_camera, selection.h).
//    Cameras do not look at their own body, so a camera's samples of a cell
//    under its car say "empty" from a metre away and would outweigh every
//    other view of that car, which is an object of everyone else's scene.

#include <Eigen/Core>

#include "common/geometry/bev_grid.h"
#include "common/geometry/hit_set.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::ego {

struct VehicleFootprint {
  float length_m = 5.0f;  // the simulator's cars with a margin
  float width_m = 2.2f;

  // A footprint with a side <= 0 holds nothing.
  bool empty() const { return length_m <= 0 || width_m <= 0; }
  // Whether a point (vehicle frame, metres) lies on it, edges included.
  bool contains(const Eigen::Vector2d& point_in_vehicle) const;
};

// Removes from `hits` the cells whose centre lies on the footprint of the
// vehicle (`vehicle_T_ego` maps the ego frame into its frame), keeping the
// others' order and validity.
void drop_cells_under(const geometry::BevGridSpec& grid, const geometry::Mat4& vehicle_T_ego, const VehicleFootprint& footprint,
                      geometry::CameraHits& hits);

}  // namespace actformer::ego

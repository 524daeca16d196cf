#pragma once
// Random camera rigs for geometry tests: an ego pose, a partner pose within
// ~120 m, and a camera with a random mount, FOV and image size.

#include <random>

#include "common/geometry/bev_grid.h"
#include "common/geometry/pinhole_camera.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::testing {

struct RandomRig {
  geometry::Mat4 world_T_ego;
  geometry::Mat4 world_T_vehicle;
  geometry::PinholeCamera camera;
};

inline RandomRig make_random_rig(std::mt19937_64& rng, double min_fov_deg = 30, double max_fov_deg = 120) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  constexpr double kPi = 3.14159265358979323846;
  RandomRig rig;
  rig.world_T_ego = geometry::make_transform({between(-500, 500), between(-500, 500), between(-1, 1)}, between(-kPi, kPi),
                                             between(-0.05, 0.05), between(-0.05, 0.05));
  const geometry::Mat4 ego_T_vehicle = geometry::make_transform(
      {between(-120, 120), between(-120, 120), between(-1, 1)}, between(-kPi, kPi), between(-0.05, 0.05));
  rig.world_T_vehicle = rig.world_T_ego * ego_T_vehicle;
  geometry::PinholeCamera& cam = rig.camera;
  cam.width = static_cast<int>(between(64, 1600));
  cam.height = static_cast<int>(between(48, 900));
  const double fov = between(min_fov_deg, max_fov_deg) * kPi / 180.0;
  cam.fx = geometry::focal_for_fov(fov, cam.width);
  cam.fy = cam.fx * between(0.9, 1.1);
  cam.cx = cam.width * between(0.4, 0.6);
  cam.cy = cam.height * between(0.4, 0.6);
  // Mostly level cameras, sometimes steeply pitched or rolled.
  const bool wild = unit(rng) < 0.2;
  cam.vehicle_T_camera = geometry::camera_mount({between(-2, 2), between(-1, 1), between(1.2, 2.2)},
                                                between(-kPi, kPi), wild ? between(-1.5, 1.5) : between(-0.1, 0.2));
  return rig;
}

}  // namespace actformer::testing

#pragma once
// How a scene looks, drawn from its seed: the lighting (sun, ambient,
// exposure, sky), the sensor-noise level, the range blur, and the seed the
// actors' paints are drawn from. Appearance changes only pixel colours: the
// depth and instance buffers never depend on it.
//
// Contract:
// - appearance_for_scene(seed) is a pure function of the seed (sim::Rng, so
//   identical on any standard library); a default-constructed
//   SceneAppearance is a fixed neutral look (the renderer's default).
// - actor_color(appearance, actor) is the actor's base paint (BGR, before
//   shading): a pure function of (appearance.seed, actor id, actor class),
//   drawn from a realistic palette of its class; it never looks at
//   `connected`, so connected vehicles have no colour of their own.
// - shade_factor is the light on a surface of the given outward normal
//   (world frame), exposure included: boxes, buildings and the ground
//   (normal +z) are all shaded with it; the sky is `sky` as is.

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim_harness/world/town.h"
#include "sim_harness/world/world.h"

namespace actformer::sim {

struct SceneAppearance {
  uint64_t seed = 0;                       // actor paints and sensor noise are drawn from it
  double sun_azimuth_rad = 0.588;          // from +x towards +y (world frame)
  double sun_elevation_rad = 1.0;          // above the horizon
  double sun_intensity = 0.55;             // diffuse light of a surface facing the sun
  double ambient = 0.45;                   // light of a surface facing away from it
  double exposure = 1.0;                   // camera gain on every shaded surface (the sky is set directly)
  cv::Vec3b sky{235, 206, 160};            // BGR, exposure applied
  // Sensor effects (camera_effects.h), per image handed out as a camera image.
  double noise_sigma = 2.0;                // grey levels, per channel
  double blur_start_m = 40.0;              // depth where the range blur begins...
  double blur_full_m = 90.0;               // ...and reaches blur_max_weight
  double blur_max_weight = 0.8;            // weight of the blurred copy at and beyond blur_full_m
  double blur_sigma_px = 1.1;              // of the blurred copy
};

// A scene's appearance from its seed (VehicleRenderer passes scenario.seed()).
// Ranges: sun azimuth [0, 2 pi), elevation [10, 70] deg, sun intensity
// [0.3, 0.7], ambient [0.25, 0.55]; the exposure (at most 2.5) brings the
// ground's light (shade_factor of +z) to [0.85, 1.1] or, in about one scene
// in five, to a dim [0.45, 0.65]; noise sigma [1.5, 3.5] grey levels
// (up to 1.5x more in dim scenes); blur from [35, 50] m, full 40-70 m farther.
SceneAppearance appearance_for_scene(uint64_t seed);

// The unit vector towards the sun (world frame).
Eigen::Vector3d sun_direction(const SceneAppearance& appearance);
// exposure * (ambient + sun_intensity * max(0, normal . sun)); normal is unit.
double shade_factor(const SceneAppearance& appearance, const Eigen::Vector3d& normal);
cv::Vec3b shade(const cv::Vec3b& base, double factor);

// The actor's base paint (BGR) and its palette entry (index into the class's palette).
cv::Vec3b actor_color(const SceneAppearance& appearance, const ActorBox& actor);
int actor_palette_index(const SceneAppearance& appearance, const ActorBox& actor);
int palette_size(ActorClass actor_class);

// The base colour of a ground surface and of building `index` (BGR, before shading).
cv::Vec3b surface_color(Surface surface);
cv::Vec3b building_color(std::size_t index);

}  // namespace actformer::sim

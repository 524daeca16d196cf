#pragma once
// The camera-geometry planes an image network takes after its RGB planes
// (features::FeatureModel: network_input_rays, network_input_ground_depth),
// computed from the calibration alone, so that a fully convolutional
// network can tell where in the camera's view a pixel lies. In this order:
//  - rays: each pixel's normalized ray ((x + 0.5 - cx) / fx, (y + 0.5 - cy) / fy);
//  - ground depth: the camera-frame depth z at which the pixel's ray meets
//    the vehicle's ground plane (vehicle z = 0, docs/CONVENTIONS.md), in
//    the semantic depth unit (/ features::kDepthScale) and at most
//    features::kMaxSurfaceDepth; a ray that never meets the ground (at or
//    above the horizon) gets that maximum. It is the road's depth where a
//    pixel sees the road, and where it sees an object, the depth of the
//    ground under the object's lowest visible point is a few pixels below.
// The intrinsics are scaled from camera.width x camera.height to the
// network's w x h input.

#include <vector>

#include "common/geometry/pinhole_camera.h"

namespace actformer::vehicle {

struct NetworkGeometry {
  bool rays = false;
  bool ground_depth = false;
  int planes() const { return (rays ? 2 : 0) + (ground_depth ? 1 : 0); }
};

// planes() x h x w floats, channel-major, for an image of w x h pixels seen by `camera`.
std::vector<float> network_geometry(const geometry::PinholeCamera& camera, int w, int h, NetworkGeometry geometry);

}  // namespace actformer::vehicle

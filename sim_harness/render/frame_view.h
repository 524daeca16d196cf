#pragma once
// Pictures of a frame for a person: the six camera images of one vehicle
// with ground-truth boxes drawn in, and a BEV top view of the town, the
// actors and that vehicle's camera footprints.

#include <vector>

#include <opencv2/core.hpp>

#include "common/geometry/pinhole_camera.h"
#include "sim_harness/render/camera_buffers.h"
#include "sim_harness/world/world.h"

namespace actformer::sim {

// Draws the wireframe of every actor with visible pixels in `buffers`.
void draw_ground_truth(const geometry::PinholeCamera& camera, const geometry::Mat4& world_T_camera,
                       const std::vector<ActorBox>& actors, CameraBuffers& buffers);

// A square top view of `half_extent_m` around `center`, `pixels` wide; actors
// in legend colours by class (connected vehicles green), not their paints.
cv::Mat draw_top_view(const World& world, const Eigen::Vector2d& center, double half_extent_m, int pixels,
                      int focus_vehicle);

// Cameras in a grid of `columns`, each labelled with its name.
cv::Mat tile_cameras(const std::vector<cv::Mat>& images, const std::vector<std::string>& names, int columns);

}  // namespace actformer::sim

#pragma once
// The frame a feature model's object attributes are expressed in
// (config::FeatureModel.object_frame), and the maps between the two.
//
//  - OBJECT_FRAME_CAMERA: semantic_layout.h as written: the object's centre
//    (X, Y, Z) and heading in the camera frame, premultiplied by objectness.
//  - OBJECT_FRAME_RAY: relative to the ray of the pixel the vector belongs
//    to, (u, v) = (x / z, y / z) of any point on that ray:
//      kCenterX = o (X - Z u) / kPositionScale   (metres beside the ray, at the centre's depth)
//      kCenterY = o (Y - Z v) / kPositionScale
//      kCenterZ = o Z / kPositionScale           (as in the camera frame)
//    and the heading as an axis, not a direction: with a its angle about
//    the camera's y axis from the ray (a = 0 along the ray, the ray's yaw
//    being atan(u)), kHeadingX = o sin 2a and kHeadingZ = o cos 2a, so that
//    a and a + pi (a car's front and its back) are the same. kHeadingY is
//    kept. What a convolutional network sees of an object does not depend
//    on where in the image it is, nor on which end of it faces forward; in
//    this frame neither does what it must say.
//
// The centre map is linear in the premultiplied channels. Back in the
// camera frame a heading is one of its axis' two directions
// (ray_to_camera_frame gives the one with a in [0, pi)); the
// fusion aligns such axial headings before it averages them. Channels other
// than centre and heading are left as they are. A sample blended from
// neighbouring pixels is taken as lying on the ray of its own image point.

#include <vector>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"
#include "common/geometry/pinhole_camera.h"

namespace actformer::features {

// semantic[kSemanticChannels], in place.
void camera_to_ray_frame(float* semantic, double u, double v);
void ray_to_camera_frame(float* semantic, double u, double v);

// The ray (x / z, y / z) through image point (x, y) of `camera` (pixel
// coordinates as geometry::CameraProjector gives them).
Eigen::Vector2d ray_of(const geometry::PinholeCamera& camera, const Eigen::Vector2d& pixel);

// Samples a model decoded (semantic: points.size() x kSemanticChannels),
// each at its image point, brought to the camera frame: nothing to do for
// OBJECT_FRAME_CAMERA.
void to_camera_frame(config::ObjectFrame frame, const geometry::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& points,
                     std::vector<float>& semantic);

}  // namespace actformer::features

#pragma once
// Our geometry in Foxglove's messages: a nanosecond stamp as a Timestamp, a
// rigid transform as a Pose or a FrameTransform, a colour. Frames are named
// by frame_names.h.

#include <cstdint>
#include <string>

#include "common/geometry/rigid_transform.h"
#include "foxglove/FrameTransforms.pb.h"
#include "foxglove/geometry.pb.h"
#include <google/protobuf/timestamp.pb.h>

namespace actformer::recording {

void set_timestamp(uint64_t stamp_ns, google::protobuf::Timestamp& out);
void set_pose(const geometry::Mat4& parent_T_child, foxglove::Pose& out);
// The pose of `child` in `parent` at stamp_ns.
void add_transform(const std::string& parent, const std::string& child, const geometry::Mat4& parent_T_child, uint64_t stamp_ns,
                   foxglove::FrameTransforms& out);
void set_color(double r, double g, double b, double a, foxglove::Color& out);

}  // namespace actformer::recording

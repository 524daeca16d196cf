#include "recording/run/foxglove_geometry.h"

#include <Eigen/Geometry>

namespace actformer::recording {
namespace {

void set_translation(const Eigen::Vector3d& t, foxglove::Vector3& out) {
  out.set_x(t.x());
  out.set_y(t.y());
  out.set_z(t.z());
}

void set_rotation(const Eigen::Matrix3d& r, foxglove::Quaternion& out) {
  const Eigen::Quaterniond q(r);
  out.set_x(q.x());
  out.set_y(q.y());
  out.set_z(q.z());
  out.set_w(q.w());
}

}  // namespace

void set_timestamp(uint64_t stamp_ns, google::protobuf::Timestamp& out) {
  out.set_seconds(static_cast<int64_t>(stamp_ns / 1'000'000'000ULL));
  out.set_nanos(static_cast<int32_t>(stamp_ns % 1'000'000'000ULL));
}

void set_pose(const geometry::Mat4& parent_T_child, foxglove::Pose& out) {
  set_translation(parent_T_child.topRightCorner<3, 1>(), *out.mutable_position());
  set_rotation(parent_T_child.topLeftCorner<3, 3>(), *out.mutable_orientation());
}

void add_transform(const std::string& parent, const std::string& child, const geometry::Mat4& parent_T_child, uint64_t stamp_ns,
                   foxglove::FrameTransforms& out) {
  foxglove::FrameTransform* t = out.add_transforms();
  set_timestamp(stamp_ns, *t->mutable_timestamp());
  t->set_parent_frame_id(parent);
  t->set_child_frame_id(child);
  set_translation(parent_T_child.topRightCorner<3, 1>(), *t->mutable_translation());
  set_rotation(parent_T_child.topLeftCorner<3, 3>(), *t->mutable_rotation());
}

void set_color(double r, double g, double b, double a, foxglove::Color& out) {
  out.set_r(r);
  out.set_g(g);
  out.set_b(b);
  out.set_a(a);
}

}  // namespace actformer::recording

#include "sim_harness/render/scene_renderer.h"

#include <algorithm>
#include <cmath>

#include "sim_harness/render/rasterizer.h"

namespace actformer::sim {
namespace {

// Is a sphere entirely outside the camera's view (behind it, or beyond a side plane)?
bool outside_view(const Eigen::Vector3d& center_cam, double radius, const geometry::PinholeCamera& cam) {
  if (center_cam.z() < -radius) return true;
  const double half_w = std::atan2(std::max(cam.cx, cam.width - cam.cx), cam.fx);
  const double half_h = std::atan2(std::max(cam.cy, cam.height - cam.cy), cam.fy);
  auto outside_side = [&](double lateral, double half_angle) {
    // Distance from the center to the plane through the origin at half_angle.
    return std::abs(lateral) * std::cos(half_angle) - center_cam.z() * std::sin(half_angle) > radius;
  };
  return outside_side(center_cam.x(), half_w) || outside_side(center_cam.y(), half_h);
}

}  // namespace

SceneRenderer::SceneRenderer(const Town& town, const SceneAppearance& appearance)
    : appearance_(appearance), ground_(town.ground) {
  for (std::size_t i = 0; i < town.buildings.size(); ++i) {
    const Building& b = town.buildings[i];
    buildings_.push_back({{b.center.x(), b.center.y(), 0.5 * b.height},
                          {b.size.x(), b.size.y(), b.height},
                          0.0,
                          building_color(i),
                          kBuildingInstanceBase + static_cast<int32_t>(i)});
  }
}

void SceneRenderer::draw_box(const Box& box, const geometry::Mat4& camera_T_world, const Eigen::Vector3d& camera_position,
                             const geometry::PinholeCamera& camera, Rasterizer& raster) const {
  const Eigen::Matrix3d rotation = camera_T_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d translation = camera_T_world.topRightCorner<3, 1>();
  if (outside_view(rotation * box.center + translation, 0.5 * box.size.norm(), camera)) return;
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Five faces (the bottom is never seen): outward normal axis and sign.
  static const int faces[5][2] = {{0, 1}, {0, -1}, {1, 1}, {1, -1}, {2, 1}};
  for (const auto& [axis, sign] : faces) {
    const Eigen::Vector3d normal = yaw.col(axis) * sign;
    const Eigen::Vector3d face_center = box.center + normal * (0.5 * box.size[axis]);
    if (normal.dot(camera_position - face_center) <= 0) continue;  // back face
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const Eigen::Vector3d du = yaw.col(u) * (0.5 * box.size[u]), dv = yaw.col(v) * (0.5 * box.size[v]);
    const std::array<Eigen::Vector3d, 4> quad = {face_center - du - dv, face_center + du - dv, face_center + du + dv,
                                                 face_center - du + dv};
    std::array<Eigen::Vector3d, 4> cam;
    for (int k = 0; k < 4; ++k) cam[k] = rotation * quad[k] + translation;
    const cv::Vec3b color = shade(box.color, shade_factor(appearance_, normal));
    raster.draw({cam[0], cam[1], cam[2]}, color, box.instance, true);
    raster.draw({cam[0], cam[2], cam[3]}, color, box.instance, true);
  }
}

void SceneRenderer::render(const geometry::PinholeCamera& camera, const geometry::Mat4& world_T_camera,
                           const std::vector<ActorBox>& actors, std::optional<uint32_t> hidden_actor,
                           CameraBuffers& out) const {
  Rasterizer raster(camera, out, appearance_.sky);
  const double ground_light = shade_factor(appearance_, Eigen::Vector3d::UnitZ());
  const geometry::Mat4 camera_T_world = geometry::inverse_rigid(world_T_camera);
  const Eigen::Matrix3d rotation = camera_T_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d translation = camera_T_world.topRightCorner<3, 1>();
  const Eigen::Vector3d camera_position = world_T_camera.topRightCorner<3, 1>();

  for (const GroundPatch& patch : ground_) {
    std::array<Eigen::Vector3d, 4> cam;
    for (int k = 0; k < 4; ++k) cam[k] = rotation * Eigen::Vector3d(patch.corners[k].x(), patch.corners[k].y(), 0) + translation;
    const cv::Vec3b color = shade(surface_color(patch.surface), ground_light);
    raster.draw({cam[0], cam[1], cam[2]}, color, kNoInstance, false);
    raster.draw({cam[0], cam[2], cam[3]}, color, kNoInstance, false);
  }
  for (const Box& building : buildings_) draw_box(building, camera_T_world, camera_position, camera, raster);
  for (const ActorBox& actor : actors) {
    if (hidden_actor && actor.id == *hidden_actor) continue;
    draw_box({actor.center, actor.size, actor.yaw, actor_color(appearance_, actor), actor_instance(actor.id)}, camera_T_world,
             camera_position, camera, raster);
  }
}

void SceneRenderer::render_rig(const std::vector<geometry::PinholeCamera>& rig, const geometry::Mat4& world_T_vehicle,
                               const std::vector<ActorBox>& actors, uint32_t vehicle_actor,
                               std::vector<CameraBuffers>& out) const {
  out.resize(rig.size());
  for (std::size_t i = 0; i < rig.size(); ++i) {
    render(rig[i], world_T_vehicle * rig[i].vehicle_T_camera, actors, vehicle_actor, out[i]);
  }
}

}  // namespace actformer::sim

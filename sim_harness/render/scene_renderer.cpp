#include "sim_harness/render/scene_renderer.h"

#include <algorithm>
#include <cmath>

#include "sim_harness/render/rasterizer.h"

namespace actformer::sim {
namespace {

const cv::Vec3b kSky(235, 206, 160);

}  // namespace

cv::Vec3b surface_color(Surface s) {
  switch (s) {
    case Surface::kGrass: return {70, 125, 85};
    case Surface::kLot: return {120, 128, 125};
    case Surface::kRoad: return {72, 72, 72};
    case Surface::kSidewalk: return {165, 168, 170};
  }
  return {0, 0, 0};
}

namespace {

cv::Vec3b shade(const cv::Vec3b& base, const Eigen::Vector3d& normal) {
  static const Eigen::Vector3d sun = Eigen::Vector3d(0.45, 0.3, 0.84).normalized();
  const double intensity = 0.45 + 0.55 * std::max(0.0, normal.dot(sun));
  return {cv::saturate_cast<uchar>(base[0] * intensity), cv::saturate_cast<uchar>(base[1] * intensity),
          cv::saturate_cast<uchar>(base[2] * intensity)};
}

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

cv::Vec3b actor_color(const ActorBox& actor) {
  if (actor.connected) return {60, 210, 60};
  switch (actor.actor_class) {
    case ActorClass::kPedestrian: return {40, 90, 235};
    case ActorClass::kTruck: return {200, 120, 40};
    case ActorClass::kCyclist: return {200, 60, 200};
    case ActorClass::kCar: break;
  }
  static const cv::Vec3b palette[] = {{40, 40, 200}, {200, 200, 200}, {30, 30, 30}, {60, 180, 220}, {150, 80, 60}, {120, 60, 160}};
  return palette[actor.id % 6];
}

SceneRenderer::SceneRenderer(const Town& town) : ground_(town.ground) {
  for (std::size_t i = 0; i < town.buildings.size(); ++i) {
    const Building& b = town.buildings[i];
    const uchar tone = static_cast<uchar>(150 + (i * 37) % 70);
    buildings_.push_back({{b.center.x(), b.center.y(), 0.5 * b.height},
                          {b.size.x(), b.size.y(), b.height},
                          0.0,
                          cv::Vec3b(tone, static_cast<uchar>(tone - 10), static_cast<uchar>(tone - 25)),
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
    const cv::Vec3b color = shade(box.color, normal);
    raster.draw({cam[0], cam[1], cam[2]}, color, box.instance, true);
    raster.draw({cam[0], cam[2], cam[3]}, color, box.instance, true);
  }
}

void SceneRenderer::render(const geometry::PinholeCamera& camera, const geometry::Mat4& world_T_camera,
                           const std::vector<ActorBox>& actors, std::optional<uint32_t> hidden_actor,
                           CameraBuffers& out) const {
  Rasterizer raster(camera, out, kSky);
  const geometry::Mat4 camera_T_world = geometry::inverse_rigid(world_T_camera);
  const Eigen::Matrix3d rotation = camera_T_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d translation = camera_T_world.topRightCorner<3, 1>();
  const Eigen::Vector3d camera_position = world_T_camera.topRightCorner<3, 1>();

  for (const GroundPatch& patch : ground_) {
    std::array<Eigen::Vector3d, 4> cam;
    for (int k = 0; k < 4; ++k) cam[k] = rotation * Eigen::Vector3d(patch.corners[k].x(), patch.corners[k].y(), 0) + translation;
    const cv::Vec3b color = surface_color(patch.surface);
    raster.draw({cam[0], cam[1], cam[2]}, color, kNoInstance, false);
    raster.draw({cam[0], cam[2], cam[3]}, color, kNoInstance, false);
  }
  for (const Box& building : buildings_) draw_box(building, camera_T_world, camera_position, camera, raster);
  for (const ActorBox& actor : actors) {
    if (hidden_actor && actor.id == *hidden_actor) continue;
    draw_box({actor.center, actor.size, actor.yaw, actor_color(actor), actor_instance(actor.id)}, camera_T_world,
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

#pragma once
// Renders the town and the actors into one camera: the ground patches
// first (painter's order, no depth test), then buildings and actor boxes
// with the depth test. Everything is flat-shaded by the scene's lighting
// (appearance.h: sun, ambient, exposure; the ground as a surface facing up)
// and actors are painted from the scene's palette draws; the appearance
// changes only the rgb buffer, never depth or instance. The sensor effects
// (camera_effects.h) are not applied here.

#include <optional>
#include <vector>

#include "common/geometry/pinhole_camera.h"
#include "common/geometry/rigid_transform.h"
#include "sim_harness/render/appearance.h"
#include "sim_harness/render/camera_buffers.h"
#include "sim_harness/world/town.h"
#include "sim_harness/world/world.h"

namespace actformer::sim {

class SceneRenderer {
 public:
  // The default appearance is a fixed neutral look (for users that read only depth and instance).
  explicit SceneRenderer(const Town& town, const SceneAppearance& appearance = SceneAppearance{});
  const SceneAppearance& appearance() const { return appearance_; }

  // `hidden_actor`: the vehicle carrying the camera, which is not drawn.
  void render(const geometry::PinholeCamera& camera, const geometry::Mat4& world_T_camera,
              const std::vector<ActorBox>& actors, std::optional<uint32_t> hidden_actor, CameraBuffers& out) const;
  // Every camera of a vehicle's rig (vehicle_T_camera mounts), hiding the vehicle itself.
  void render_rig(const std::vector<geometry::PinholeCamera>& rig, const geometry::Mat4& world_T_vehicle,
                  const std::vector<ActorBox>& actors, uint32_t vehicle_actor, std::vector<CameraBuffers>& out) const;

 private:
  struct Box {
    Eigen::Vector3d center, size;
    double yaw;
    cv::Vec3b color;
    int32_t instance;
  };
  void draw_box(const Box& box, const geometry::Mat4& camera_T_world, const Eigen::Vector3d& camera_position,
                const geometry::PinholeCamera& camera, class Rasterizer& raster) const;

  SceneAppearance appearance_;
  std::vector<GroundPatch> ground_;
  std::vector<Box> buildings_;
};

}  // namespace actformer::sim

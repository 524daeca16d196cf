#pragma once
// The simulator as a vehicle's sensors. Both read the frames a WorldFeed
// stored in a WorldHistory and render the vehicle's rig from the scenario:
//   SimulatedCameras (a CameraSource): the BGR images, for a real backbone
//     such as vehicle::OnnxBackbone;
//   SimulatedSensors (a SensorSource): render plus the simulated backbone,
//     which reads ground truth (the default).
// A frame not (or no longer) in the history is an error.
//
// Appearance: the scene's look (lighting, actor paints) comes from
// appearance_for_scene(scenario.seed()) and is part of rendering; it never
// changes depth or instance. The per-image sensor effects (range blur,
// noise; camera_effects.h) are applied only to the images handed out as
// camera images: SimulatedCameras::grab uses render_camera_images, and a
// trainer that wants the same pixels with the buffers calls it too.
// SimulatedSensors::capture renders without them (its backbone reads only
// depth and instance).

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "actformer/config/scenario.pb.h"
#include "common/vehicle/camera_source.h"
#include "common/vehicle/sensor_source.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/sensors/simulated_backbone.h"
#include "sim_harness/sensors/world_history.h"

namespace actformer::sim {

// Renders one connected vehicle's rig for a frame of the history.
class VehicleRenderer {
 public:
  VehicleRenderer(const config::Scenario& scenario, uint32_t vehicle_id, std::shared_ptr<const WorldHistory> history);

  struct Rendered {
    std::shared_ptr<const WorldFrame> world;
    geometry::Mat4 world_T_vehicle;
    std::vector<CameraBuffers> buffers;
  };
  // The rig's buffers without sensor effects (what the simulated backbone reads).
  Result<Rendered> render(uint64_t frame_id) const;
  // render() plus the sensor effects on every camera's rgb (depth and
  // instance as render() gives them): the exact pixels SimulatedCameras::grab
  // hands out for this frame.
  Result<Rendered> render_camera_images(uint64_t frame_id) const;
  // The sensor effects of frame `frame_id` on buffers render(frame_id) made, in place.
  void apply_camera_effects(uint64_t frame_id, Rendered& rendered) const;
  const SceneAppearance& appearance() const { return renderer_.appearance(); }
  // What the simulated backbone reads of a render: every camera's buffers,
  // calibration and pose, and the frame's ground truth (borrowed from `rendered`).
  RenderedFrame backbone_input(const Rendered& rendered) const;
  const std::vector<geometry::PinholeCamera>& rig() const { return rig_; }
  const std::vector<std::string>& names() const { return names_; }
  uint32_t vehicle_id() const { return vehicle_id_; }

 private:
  uint32_t vehicle_id_;
  std::shared_ptr<const WorldHistory> history_;
  Town town_;
  SceneRenderer renderer_;
  std::vector<geometry::PinholeCamera> rig_;
  std::vector<std::string> names_;
};

class SimulatedCameras final : public vehicle::CameraSource {
 public:
  SimulatedCameras(const config::Scenario& scenario, uint32_t vehicle_id, std::shared_ptr<const WorldHistory> history)
      : renderer_(scenario, vehicle_id, std::move(history)) {}
  Result<vehicle::CameraFrame> grab(const vehicle::FrameTick& tick) override;

 private:
  VehicleRenderer renderer_;
};

class SimulatedSensors final : public vehicle::SensorSource {
 public:
  SimulatedSensors(const config::Scenario& scenario, uint32_t vehicle_id, std::shared_ptr<const WorldHistory> history,
                   features::FeatureModel model)
      : renderer_(scenario, vehicle_id, std::move(history)), backbone_(std::move(model)) {}
  Result<vehicle::FrameFeatures> capture(const vehicle::FrameTick& tick) override;
  // The kept images are the render's colour, without sensor effects.
  void keep_images(bool keep) override { keep_images_.store(keep); }

 private:
  VehicleRenderer renderer_;
  SimulatedBackbone backbone_;
  std::atomic<bool> keep_images_{false};
};

}  // namespace actformer::sim

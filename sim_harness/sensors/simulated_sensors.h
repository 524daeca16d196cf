#pragma once
// The simulator as a vehicle's sensors. Both read the frames a WorldFeed
// stored in a WorldHistory and render the vehicle's rig from the scenario:
//   SimulatedCameras (a CameraSource): the BGR images, for a real backbone
//     such as vehicle::OnnxBackbone;
//   SimulatedSensors (a SensorSource): render plus the simulated backbone,
//     which reads ground truth (the default).
// A frame not (or no longer) in the history is an error.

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
  Result<Rendered> render(uint64_t frame_id) const;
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

 private:
  VehicleRenderer renderer_;
  SimulatedBackbone backbone_;
};

}  // namespace actformer::sim

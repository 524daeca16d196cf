#include "sim_harness/sensors/vehicle_sensors.h"

#include "common/vehicle/backbone_sensor_source.h"
#include "common/vehicle/onnx_backbone.h"
#include "sim_harness/sensors/simulated_sensors.h"

namespace actformer::sim {

Result<std::shared_ptr<vehicle::SensorSource>> make_vehicle_sensors(const std::string& backbone, const std::string& onnx_path,
                                                                    const config::Scenario& scenario, uint32_t vehicle_id,
                                                                    std::shared_ptr<const WorldHistory> history,
                                                                    const features::FeatureModel& model) {
  if (backbone == "sim") return std::shared_ptr<vehicle::SensorSource>(std::make_shared<SimulatedSensors>(scenario, vehicle_id, history, model));
  if (backbone != "onnx") return Status::invalid_argument("backbone must be sim or onnx, got '" + backbone + "'");
  auto onnx = vehicle::OnnxBackbone::load(onnx_path, model.stride());
  if (!onnx.is_ok()) return onnx.status();
  return std::shared_ptr<vehicle::SensorSource>(std::make_shared<vehicle::BackboneSensorSource>(
      std::make_unique<SimulatedCameras>(scenario, vehicle_id, std::move(history)), std::move(onnx).value()));
}

}  // namespace actformer::sim

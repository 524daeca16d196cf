#include "sim_harness/sensors/vehicle_sensors.h"

#include "common/vehicle/backbone_choice.h"
#include "common/vehicle/backbone_sensor_source.h"
#include "sim_harness/sensors/simulated_sensors.h"

namespace actformer::sim {

Result<std::shared_ptr<vehicle::SensorSource>> make_vehicle_sensors(config::BackboneKind backbone, const std::string& onnx_path,
                                                                    const config::Scenario& scenario, uint32_t vehicle_id,
                                                                    std::shared_ptr<const WorldHistory> history,
                                                                    const features::FeatureModel& model) {
  if (backbone == config::BACKBONE_SIM) {
    if (model.learned()) return Status::invalid_argument("--backbone sim needs a simulated feature model, '" + model.name() + "' is learned");
    return std::shared_ptr<vehicle::SensorSource>(std::make_shared<SimulatedSensors>(scenario, vehicle_id, history, model));
  }
  auto network = vehicle::network_for(backbone, onnx_path, model);
  if (!network.is_ok()) return network.status();
  return std::shared_ptr<vehicle::SensorSource>(std::make_shared<vehicle::BackboneSensorSource>(
      std::make_unique<SimulatedCameras>(scenario, vehicle_id, std::move(history)), std::move(network).value()));
}

}  // namespace actformer::sim

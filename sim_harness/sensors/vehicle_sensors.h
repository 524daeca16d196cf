#pragma once
// A vehicle's sensors as its main() chooses them by flag: `backbone` "sim"
// (SimulatedSensors: render plus the simulated backbone) or "onnx" (the
// simulator's camera images through the ONNX network at `onnx_path`, whose
// stride is the model's). The error names the network that did not load.

#include <memory>
#include <string>

#include "common/features/feature_model.h"
#include "common/vehicle/sensor_source.h"
#include "sim_harness/sensors/world_history.h"

namespace actformer::sim {

Result<std::shared_ptr<vehicle::SensorSource>> make_vehicle_sensors(const std::string& backbone, const std::string& onnx_path,
                                                                    const config::Scenario& scenario, uint32_t vehicle_id,
                                                                    std::shared_ptr<const WorldHistory> history,
                                                                    const features::FeatureModel& model);

}  // namespace actformer::sim

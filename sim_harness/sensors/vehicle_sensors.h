#pragma once
// A vehicle's sensors as its main() chooses them by flag: the backbone
// `net` (the default: the simulator's camera images through the shipped
// network), `onnx` (the same images through the network at `onnx_path`)
// or `sim` (SimulatedSensors: render plus the simulated oracle backbone).
// `model` is the features' model (vehicle::feature_model_for). The error
// names the network that did not load.

#include <memory>
#include <string>

#include "actformer/config/record.pb.h"
#include "common/features/feature_model.h"
#include "common/vehicle/sensor_source.h"
#include "sim_harness/sensors/world_history.h"

namespace actformer::sim {

Result<std::shared_ptr<vehicle::SensorSource>> make_vehicle_sensors(config::BackboneKind backbone, const std::string& onnx_path,
                                                                    const config::Scenario& scenario, uint32_t vehicle_id,
                                                                    std::shared_ptr<const WorldHistory> history,
                                                                    const features::FeatureModel& model);

}  // namespace actformer::sim

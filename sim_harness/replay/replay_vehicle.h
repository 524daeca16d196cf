#pragma once
// The vehicle a vehicle process runs on, chosen by its flags: the
// simulator's (sim::simulated_vehicle), or with --dataset one agent of a
// recorded scene. A replayed vehicle's scenario is the one derived from the
// scene (dataset_scene.h), its world history is filled by the world feed as
// in a simulated run (the dataset clock publishes the annotations as the
// frame's actors), and its sensors are the agent's recorded images through
// the image backbone of --backbone. --backbone sim is refused: it builds
// features from the simulator's ground truth, which a dataset does not have.

#include <CLI/CLI.hpp>

#include "sim_harness/replay/dataset_flags.h"
#include "sim_harness/sensors/simulated_vehicle.h"

namespace actformer::replay {

// The vehicle flags (sim::add_vehicle_flags) and the dataset flags.
void add_vehicle_source_flags(CLI::App& app, sim::VehicleFlags& vehicle, DatasetFlags& dataset, bool with_model = true);

// Vehicle `vehicle_id`; `model` when given, else the flags' model.
Result<sim::SimulatedVehicle> vehicle_for(const sim::VehicleFlags& flags, const DatasetFlags& dataset, uint32_t vehicle_id,
                                          const features::FeatureModel* model = nullptr);

}  // namespace actformer::replay

#pragma once
// What a vehicle process (an agent or the ego) takes from the simulator:
// its scenario, the world history its sensors (and the ego's grader) read,
// and its sensors (vehicle_sensors.h), chosen by the flags every vehicle
// process shares. Then, once its node exists, the world feed that ticks the
// node and the frame-path report (NodeReady) of the node and the feed,
// started; the feed and the report are made after the node, so they stop
// first.

#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "common/config/vocabulary.h"
#include "common/features/feature_model.h"
#include "common/pubsub/frame_path_report.h"
#include "sim_harness/sensors/world_feed.h"

namespace actformer::sim {

struct VehicleFlags {
  std::string scenario;      // built-in name or .pbtxt path (default: kDefaultScenario)
  std::string model_path;    // feature model (default: the backbone's); the ego reads its own from EgoFlags
  std::string backbone = config::name_of(config::kDefaultBackbone);  // a config::BackboneKind name
  std::string onnx_path;
};
// --scenario, --backbone, --onnx, and --model unless with_model is false.
void add_vehicle_flags(CLI::App& app, VehicleFlags& flags, bool with_model = true);

struct SimulatedVehicle {
  config::Scenario scenario;
  features::FeatureModel model;
  std::shared_ptr<WorldHistory> history;
  std::shared_ptr<vehicle::SensorSource> sensors;
};
// The features' model: `given` when there is one, else the backbone's
// (vehicle::feature_model_for, with the flags' --model).
Result<features::FeatureModel> vehicle_model(const VehicleFlags& flags, config::BackboneKind backbone, const features::FeatureModel* given);

// The vehicle `vehicle_id` of the scenario; `model` when given, else the flags' model.
Result<SimulatedVehicle> simulated_vehicle(const VehicleFlags& flags, uint32_t vehicle_id,
                                           const features::FeatureModel* model = nullptr);

struct FeedWiring {
  std::unique_ptr<WorldFeed> feed;
  std::unique_ptr<pubsub::FramePathReport> paths;
};
// Subscribes the world feed of `vehicle_id` on `bus` (ticks go to `sink`)
// and starts the report of the node's paths (`declare_node_paths`) and the feed's.
Result<FeedWiring> wire_world_feed(pubsub::Bus& bus, const SimulatedVehicle& vehicle, uint32_t vehicle_id, WorldFeed::Sink sink,
                                   const std::function<void(pubsub::FramePathReport&)>& declare_node_paths);

}  // namespace actformer::sim

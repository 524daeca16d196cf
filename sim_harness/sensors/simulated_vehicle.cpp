#include "sim_harness/sensors/simulated_vehicle.h"

#include "common/config/name_check.h"
#include "common/config/vocabulary.h"
#include "common/vehicle/backbone_choice.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/vehicle_sensors.h"

namespace actformer::sim {

void add_vehicle_flags(CLI::App& app, VehicleFlags& flags, bool with_model) {
  flags.scenario = kDefaultScenario;
  app.add_option("--scenario", flags.scenario, "built-in name or .pbtxt path");
  if (with_model) app.add_option("--model", flags.model_path, "feature model file (default: the backbone's own)");
  app.add_option("--backbone", flags.backbone,
                 "net (the shipped network on the camera images), sim (the simulator's ground-truth oracle) or onnx (--onnx FILE)")
      ->check(config::name_check(config::parse_backbone_kind))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // the launcher's --backbone, then an --agent-arg's
  app.add_option("--onnx", flags.onnx_path, "ONNX network for --backbone onnx (its features follow --model)");
}

Result<features::FeatureModel> vehicle_model(const VehicleFlags& flags, config::BackboneKind backbone, const features::FeatureModel* given) {
  if (given != nullptr) return *given;
  return vehicle::feature_model_for(backbone, flags.model_path);
}

Result<SimulatedVehicle> simulated_vehicle(const VehicleFlags& flags, uint32_t vehicle_id, const features::FeatureModel* model) {
  SimulatedVehicle vehicle;
  auto scenario = load_scenario(flags.scenario.empty() ? kDefaultScenario : flags.scenario);
  if (!scenario.is_ok()) return scenario.status();
  vehicle.scenario = std::move(scenario).value();
  if (vehicle_id >= static_cast<uint32_t>(vehicle.scenario.connected().count())) {
    return Status::invalid_argument("--id " + std::to_string(vehicle_id) + ": the scenario has connected vehicles 0.." +
                                    std::to_string(vehicle.scenario.connected().count() - 1));
  }
  auto backbone = config::parse_backbone_kind(flags.backbone);
  if (!backbone.is_ok()) return backbone.status();
  auto chosen = vehicle_model(flags, *backbone, model);
  if (!chosen.is_ok()) return chosen.status();
  vehicle.model = std::move(chosen).value();
  vehicle.history = std::make_shared<WorldHistory>();
  auto sensors = make_vehicle_sensors(*backbone, flags.onnx_path, vehicle.scenario, vehicle_id, vehicle.history, vehicle.model);
  if (!sensors.is_ok()) return sensors.status();
  vehicle.sensors = std::move(sensors).value();
  return vehicle;
}

Result<FeedWiring> wire_world_feed(pubsub::Bus& bus, const SimulatedVehicle& vehicle, uint32_t vehicle_id, WorldFeed::Sink sink,
                                   const std::function<void(pubsub::FramePathReport&)>& declare_node_paths) {
  FeedWiring wiring;
  auto feed = WorldFeed::create(bus, vehicle.scenario, vehicle_id, vehicle.history, std::move(sink));
  if (!feed.is_ok()) return feed.status();
  wiring.feed = std::move(feed).value();
  auto paths = pubsub::FramePathReport::create(bus);
  if (!paths.is_ok()) return paths.status();
  wiring.paths = std::move(paths).value();
  declare_node_paths(*wiring.paths);
  wiring.feed->declare_paths(*wiring.paths);
  wiring.paths->start();
  return wiring;
}

}  // namespace actformer::sim

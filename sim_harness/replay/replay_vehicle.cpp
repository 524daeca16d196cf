#include "sim_harness/replay/replay_vehicle.h"

#include <spdlog/spdlog.h>

#include "common/config/vocabulary.h"
#include "common/vehicle/backbone_choice.h"
#include "common/vehicle/backbone_sensor_source.h"
#include "sim_harness/replay/dataset_scene.h"

namespace actformer::replay {

void add_vehicle_source_flags(CLI::App& app, sim::VehicleFlags& vehicle, DatasetFlags& dataset, bool with_model) {
  sim::add_vehicle_flags(app, vehicle, with_model);
  add_dataset_flags(app, dataset);
}

Result<sim::SimulatedVehicle> vehicle_for(const sim::VehicleFlags& flags, const DatasetFlags& dataset, uint32_t vehicle_id,
                                          const features::FeatureModel* model) {
  if (!dataset.enabled()) return sim::simulated_vehicle(flags, vehicle_id, model);
  auto backbone = config::parse_backbone_kind(flags.backbone);
  if (!backbone.is_ok()) return backbone.status();
  if (*backbone == config::BACKBONE_SIM) {
    return Status::invalid_argument("--backbone sim cannot run on a dataset: it builds features from the simulator's ground truth, "
                                    "which a recording does not have (use --backbone net or onnx)");
  }
  auto scene = DatasetScene::open(dataset);
  if (!scene.is_ok()) return scene.status();
  auto cameras = (*scene)->cameras(vehicle_id);
  if (!cameras.is_ok()) return cameras.status();
  sim::SimulatedVehicle vehicle;
  vehicle.scenario = (*scene)->scenario();
  auto chosen = sim::vehicle_model(flags, *backbone, model);
  if (!chosen.is_ok()) return chosen.status();
  vehicle.model = std::move(chosen).value();
  auto network = vehicle::network_for(*backbone, flags.onnx_path, vehicle.model);
  if (!network.is_ok()) return network.status();
  vehicle.history = std::make_shared<sim::WorldHistory>();
  vehicle.sensors = std::make_shared<vehicle::BackboneSensorSource>(std::move(cameras).value(), std::move(network).value());
  spdlog::info("vehicle {} replays {} of {}", vehicle_id, (*scene)->describe(), dataset.dir);
  return vehicle;
}

}  // namespace actformer::replay

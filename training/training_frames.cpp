#include "training/training_frames.h"

#include <memory>
#include <sstream>

#include "common/config/scenario_loader.h"
#include "ego/camera_sampling.h"
#include "ego/selection.h"
#include "sim_harness/grading/grader.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/vehicle_sensors.h"
#include "sim_harness/world/world.h"
#include "training/pair_oracle.h"

namespace actformer::training {
namespace {

// The shipped selector was trained on hit sets that keep the cells under
// each camera's own car (the ego leaves them out since); reproducing it
// (ctest -L train) needs the same sets, so training keeps them.
const ego::VehicleFootprint kHitsAsTrained{0, 0};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  return parts;
}

// The ego's own cameras at every cell they hit, fused.
std::vector<ego::FusedCell> own_fused(const geometry::BevGridSpec& grid, const vehicle::FrameFeatures& own,
                                      const features::FeatureModel& model, ego::PsaFusion& fusion) {
  for (const vehicle::CameraFeatures& cam : own.cameras) {
    const ego::PartnerCamera pc{0, 0, cam.camera_id, cam.camera, own.world_T_vehicle};
    const ego::CameraSelection sel = ego::score_camera(grid, pc, own.world_T_vehicle, nullptr, kHitsAsTrained);
    auto samples = ego::sample_camera(grid, cam, own.world_T_vehicle, own.world_T_vehicle, sel.hits.cells, sel.hits.ref_valid, model, 0);
    if (samples) fusion.add(std::move(*samples));
  }
  return fusion.fuse();
}

TrainingFrame frame_for_ego(const geometry::BevGridSpec& grid, const std::vector<vehicle::FrameFeatures>& vehicles, std::size_t ego_index,
                            const std::vector<CellTarget>& targets, const features::FeatureModel& model) {
  const vehicle::FrameFeatures& own = vehicles[ego_index];
  ego::PsaFusion own_fusion(grid);
  const std::vector<ego::FusedCell> own_cells = own_fused(grid, own, model, own_fusion);
  TrainingFrame frame;
  frame.queries = ego::query_features(grid, own_cells, ego::query_embedding());
  const float cell_size = static_cast<float>(std::min(grid.dx(), grid.dy()));
  const ego::GeometricPrior prior(grid, ego::ego_sees_well(grid, own, ego::kDefaultReliableRangeM, ego::kPriorOcclusionMarginM));
  int car = 1;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    if (v == ego_index) continue;
    for (const vehicle::CameraFeatures& cam : vehicles[v].cameras) {
      const ego::PartnerCamera pc{car, static_cast<uint32_t>(v), cam.camera_id, cam.camera, vehicles[v].world_T_vehicle};
      const ego::CameraSelection sel = ego::score_camera(grid, pc, own.world_T_vehicle, &prior, kHitsAsTrained);  // R_hit, and the prior's I there
      auto samples = ego::sample_camera(grid, cam, vehicles[v].world_T_vehicle, own.world_T_vehicle, sel.hits.cells, sel.hits.ref_valid, model, car);
      if (!samples) continue;
      const auto projector = geometry::CameraProjector::create(cam.camera, vehicles[v].world_T_vehicle, own.world_T_vehicle);
      ego::PsaFusion with = own_fusion;
      with.add(std::move(*samples));
      const std::vector<float> gains = pair_gains(own_cells, with.fuse(), targets, sel.hits.cells, cell_size);
      const auto camera = static_cast<uint32_t>(frame.ego_to_image.size());
      frame.ego_to_image.push_back(ego::ego_to_image(*projector));
      for (std::size_t i = 0; i < gains.size(); ++i) frame.pairs.push_back({sel.hits.cells[i], camera, gains[i], sel.scores[i]});
    }
    ++car;
  }
  return frame;
}

}  // namespace

Result<FrameSpec> parse_frame_spec(const std::string& text) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() < 2 || parts.size() > 3 || parts[0].empty()) {
    return Status::invalid_argument("frame set '" + text + "' is not SCENARIO:SEED[,SEED...][:CARS]");
  }
  FrameSpec spec;
  spec.scenario = parts[0];
  spec.seeds.clear();
  try {
    for (const std::string& seed : split(parts[1], ',')) spec.seeds.push_back(std::stoull(seed));
    if (parts.size() == 3) spec.cars = std::stoi(parts[2]);
  } catch (const std::exception&) {
    return Status::invalid_argument("frame set '" + text + "': seeds and cars must be numbers");
  }
  if (spec.seeds.empty() || spec.cars < 0) return Status::invalid_argument("frame set '" + text + "': no seeds, or negative cars");
  return spec;
}

Result<FrameSpec> parse_frame_spec(const std::string& text, const FrameSpec& shape) {
  auto spec = parse_frame_spec(text);
  if (!spec.is_ok()) return spec;
  spec->frames = shape.frames;
  spec->frame_step = shape.frame_step;
  spec->egos_per_frame = shape.egos_per_frame;
  spec->image_width = shape.image_width;
  return spec;
}

config::Scenario scenario_for(const config::Scenario& base, const FrameSpec& spec, uint64_t seed) {
  config::Scenario scenario = base;
  scenario.set_seed(seed);
  if (spec.cars > 0) {
    scenario.mutable_connected()->set_count(std::min(spec.cars, scenario.connected().count()));
    while (scenario.connected().spawn_size() > scenario.connected().count()) scenario.mutable_connected()->mutable_spawn()->RemoveLast();
  }
  if (spec.image_width > 0) {
    scenario.mutable_rig()->set_image_height(spec.image_width * scenario.rig().image_height() / scenario.rig().image_width());
    scenario.mutable_rig()->set_image_width(spec.image_width);
  }
  return scenario;
}

Result<std::vector<TrainingFrame>> make_training_frames(const FrameSpec& spec, const features::FeatureModel& model,
                                                        config::BackboneKind backbone,
                                                        const std::function<void(const std::string&)>& progress) {
  auto base = sim::load_scenario(spec.scenario);
  if (!base.is_ok()) return base.status();
  std::vector<TrainingFrame> frames;
  for (uint64_t seed : spec.seeds) {
    const config::Scenario scenario = scenario_for(*base, spec, seed);
    auto world = sim::World::create(scenario);
    if (!world.is_ok()) return world.status();
    const geometry::BevGridSpec grid = config::bev_grid_of(scenario);
    auto history = std::make_shared<sim::WorldHistory>(4);
    std::vector<std::shared_ptr<vehicle::SensorSource>> sensors;
    for (int v = 0; v < scenario.connected().count(); ++v) {
      auto source = sim::make_vehicle_sensors(backbone, "", scenario, static_cast<uint32_t>(v), history, model);
      if (!source.is_ok()) return source.status();
      sensors.push_back(std::move(source).value());
    }
    for (int f = 0; f < spec.frames; ++f, world->step()) {
      if (f % std::max(spec.frame_step, 1) != 0) continue;
      auto world_frame = std::make_shared<sim::WorldFrame>();
      world_frame->frame_id = static_cast<uint64_t>(f);
      world_frame->actors = world->actors();
      history->push(world_frame);
      std::vector<vehicle::FrameFeatures> vehicles;
      for (auto& s : sensors) {
        auto features = s->capture({static_cast<uint64_t>(f), 0, false, 0});
        if (!features.is_ok()) return features.status();
        vehicles.push_back(std::move(features).value());
      }
      const std::size_t egos = std::min<std::size_t>(static_cast<std::size_t>(std::max(spec.egos_per_frame, 1)), vehicles.size());
      for (std::size_t e = 0; e < egos && vehicles.size() > 1; ++e) {
        const auto truth = grading::ground_truth_in_range(*world_frame, static_cast<uint32_t>(e), grid);
        frames.push_back(frame_for_ego(grid, vehicles, e, cell_targets(grid, truth), model));
        frames.back().source = spec.scenario + " seed " + std::to_string(seed) + " frame " + std::to_string(f) + " ego " + std::to_string(e);
      }
      if (progress) progress(spec.scenario + " seed " + std::to_string(seed) + " frame " + std::to_string(f));
    }
  }
  return frames;
}

}  // namespace actformer::training

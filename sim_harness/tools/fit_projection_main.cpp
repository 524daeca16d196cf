// actformer_fit_projection: the channel-reducing codec's projection.
// Runs the scenario's world, captures every connected vehicle's features
// through its backbone (--backbone) on `--frames` frames, takes the served
// vectors of every `--pixel-step`-th feature pixel, and writes the feature
// model with a `--rank` projection fitted to them (features/projection_fit.h):
// `--objective energy` keeps the most of the served vectors' energy (the
// default for a simulated model), `decoded` the most of what the ego
// decodes, with the projection's own decoder (the default for a learned
// model). Deterministic for a scenario, model and flags.
//
//   actformer_fit_projection --rank 8 --out models/backbone_k8.pbtxt

#include <CLI/CLI.hpp>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <optional>

#include "common/config/name_check.h"
#include "common/core/name_table.h"
#include "common/config/vocabulary.h"
#include "common/features/projection_fit.h"
#include "common/vehicle/backbone_choice.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/vehicle_sensors.h"
#include "sim_harness/world/world.h"

namespace {

using namespace actformer;

// Adds the served vectors of every step-th pixel of each camera.
void accumulate(const vehicle::FrameFeatures& frame, int step, features::ProjectionFit& fit) {
  for (const vehicle::CameraFeatures& cam : frame.cameras) {
    const std::size_t pixels = static_cast<std::size_t>(cam.map.width) * cam.map.height;
    std::vector<float> picked;
    for (std::size_t p = 0; p < pixels; p += static_cast<std::size_t>(step)) {
      const float* v = cam.map.data.data() + p * cam.map.channels;
      picked.insert(picked.end(), v, v + cam.map.channels);
    }
    const std::size_t n = picked.size() / cam.map.channels;
    fit.add(cam.serve(picked, n).data(), n);
  }
}

// --objective's one name table, for the command line and the log.
const NameTable<features::ProjectionObjective, 2> kObjectives{
    "objective", {{{features::ProjectionObjective::kEnergy, "energy"}, {features::ProjectionObjective::kDecoded, "decoded"}}}};

int fail(const std::string& message) {
  spdlog::error("{}", message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fit the projected codec's k x C projection by PCA of a backbone's features"};
  std::string scenario_name = sim::kDefaultScenario, model_path, out, backbone_name = config::name_of(config::kDefaultBackbone), onnx_path;
  int rank = 8, frames = 10, step = 7;
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--backbone", backbone_name, config::backbone_kind_names())->check(config::name_check(config::parse_backbone_kind));
  app.add_option("--onnx", onnx_path, "ONNX network for --backbone onnx");
  app.add_option("--model", model_path, "feature model to add the projection to (default: the backbone's)");
  uint64_t seed = 0;
  app.add_option("--seed", seed, "the world's seed (default: the scenario's); fit on a seed you do not measure on");
  app.add_option("--rank", rank, "k, channels kept")->check(CLI::Range(1, 4096));
  app.add_option("--frames", frames, "frames to fit on")->check(CLI::Range(1, 10000));
  app.add_option("--pixel-step", step, "use every n-th feature pixel")->check(CLI::Range(1, 1000));
  std::string objective_name;
  app.add_option("--objective", objective_name, "energy (of the served vectors) or decoded (what the ego decodes); default: energy for a simulated model, decoded for a learned one")
      ->check(config::name_check([](const std::string& name) { return kObjectives.parse(name); }));
  app.add_option("--out", out, "the feature model with the projection (Protobuf text)")->required();
  CLI11_PARSE(app, argc, argv);

  const config::BackboneKind backbone = *config::parse_backbone_kind(backbone_name);
  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) return fail(scenario.status().message());
  if (seed > 0) scenario->set_seed(seed);
  auto model = vehicle::feature_model_for(backbone, model_path);
  if (!model.is_ok()) return fail(model.status().message());
  if (rank > model->channels()) return fail("--rank " + std::to_string(rank) + ": the model serves " + std::to_string(model->channels()) + " channels");
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) return fail(world.status().message());
  auto history = std::make_shared<sim::WorldHistory>(4);
  std::vector<std::shared_ptr<vehicle::SensorSource>> vehicles;
  for (int v = 0; v < scenario->connected().count(); ++v) {
    auto sensors = sim::make_vehicle_sensors(backbone, onnx_path, *scenario, static_cast<uint32_t>(v), history, *model);
    if (!sensors.is_ok()) return fail(sensors.status().message());
    vehicles.push_back(std::move(sensors).value());
  }
  std::optional<features::ProjectionObjective> objective;
  if (!objective_name.empty()) objective = *kObjectives.parse(objective_name);
  if (!objective) objective = model->learned() ? features::ProjectionObjective::kDecoded : features::ProjectionObjective::kEnergy;
  features::ProjectionFit fit = features::ProjectionFit::of(*objective, *model->basis);
  for (int f = 0; f < frames; ++f) {
    auto frame = std::make_shared<sim::WorldFrame>();
    frame->frame_id = static_cast<uint64_t>(f);
    frame->actors = world->actors();
    history->push(frame);
    for (auto& sensors : vehicles) {
      auto features = sensors->capture({static_cast<uint64_t>(f), 0, false, 0});
      if (!features.is_ok()) return fail("frame " + std::to_string(f) + ": " + features.status().message());
      accumulate(*features, step, fit);
    }
    world->step();
  }
  const features::ProjectionFit::Fit projection = fit.fit(rank);
  config::FeatureModel out_model = model->config;
  features::set_projection(out_model, projection);
  out_model.set_name(model->name() + (*objective == features::ProjectionObjective::kEnergy ? "+pca" : "+dec") + std::to_string(rank));
  std::string text;
  google::protobuf::TextFormat::PrintToString(out_model, &text);
  std::ofstream(out) << text;
  if (auto check = features::load_feature_model(out); !check.is_ok()) return fail(check.status().message());
  spdlog::info("wrote {}: objective {}, rank {} of {} channels keeps {:.6f} of the fitted energy ({} vectors, {} frames)", out, kObjectives.name(*objective), rank,
               model->channels(), projection.energy_kept, fit.count(), frames);
  if (*objective == features::ProjectionObjective::kDecoded) {
    spdlog::info("the decoded semantic channels keep {:.6f} (weighted, scaled squared error {:.6f})", 1 - projection.decoded_error, projection.decoded_error);
  }
  return 0;
}

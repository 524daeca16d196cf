#include "training/backbone_samples.h"

#include "common/features/semantic_layout.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_backbone.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "sim_harness/world/world.h"

namespace actformer::training {
namespace {

// One vehicle's cameras at a frame: images with the sensor effects, targets from the teacher.
Status add_vehicle_samples(const sim::VehicleRenderer& renderer, const sim::SimulatedBackbone& teacher, const sim::WorldFrame& world,
                           const std::string& where, std::vector<BackboneSample>& out) {
  auto rendered = renderer.render_camera_images(world.frame_id);
  if (!rendered.is_ok()) return rendered.status();
  auto targets = teacher.run(renderer.backbone_input(*rendered));
  if (!targets.is_ok()) return targets.status();
  for (std::size_t i = 0; i < targets->size(); ++i) {
    const sampling::FeatureMap& map = (*targets)[i].map;
    BackboneSample sample;
    sample.source = where + " camera " + renderer.names()[i];
    sample.bgr = rendered->buffers[i].rgb.clone();
    sample.camera = renderer.rig()[i];
    sample.height = map.height;
    sample.width = map.width;
    const std::size_t pixels = static_cast<std::size_t>(map.width) * map.height;
    sample.target.resize(pixels * features::kSemanticChannels);
    for (std::size_t p = 0; p < pixels; ++p) {
      for (int c = 0; c < features::kSemanticChannels; ++c) sample.target[c * pixels + p] = map.data[p * map.channels + c];
    }
    out.push_back(std::move(sample));
  }
  return Status::ok();
}

}  // namespace

features::FeatureModel teacher_model() {
  config::FeatureModel config;
  config::NoiseModel& noise = *config.mutable_noise();
  noise.set_depth_sigma_base_m(0);
  noise.set_depth_sigma_per_m(0);
  noise.set_miss_probability_small(0);
  noise.set_miss_probability_hidden(0);
  noise.set_false_positives_per_camera(0);
  noise.set_feature_sigma(0);
  return *features::make_feature_model(std::move(config), "teacher");
}

Result<std::vector<BackboneSample>> make_backbone_samples(const FrameSpec& spec, const std::function<void(const std::string&)>& progress) {
  auto base = sim::load_scenario(spec.scenario);
  if (!base.is_ok()) return base.status();
  const sim::SimulatedBackbone teacher(teacher_model());
  std::vector<BackboneSample> samples;
  for (uint64_t seed : spec.seeds) {
    const config::Scenario scenario = scenario_for(*base, spec, seed);
    auto world = sim::World::create(scenario);
    if (!world.is_ok()) return world.status();
    auto history = std::make_shared<sim::WorldHistory>(4);
    const int vehicles = spec.egos_per_frame > 0 ? std::min(spec.egos_per_frame, scenario.connected().count()) : scenario.connected().count();
    std::vector<std::unique_ptr<sim::VehicleRenderer>> renderers;
    for (int v = 0; v < vehicles; ++v) renderers.push_back(std::make_unique<sim::VehicleRenderer>(scenario, static_cast<uint32_t>(v), history));
    for (int f = 0; f < spec.frames; ++f, world->step()) {
      if (f % std::max(spec.frame_step, 1) != 0) continue;
      auto frame = std::make_shared<sim::WorldFrame>();
      frame->frame_id = static_cast<uint64_t>(f);
      frame->actors = world->actors();
      history->push(frame);
      const std::string where = spec.scenario + " seed " + std::to_string(seed) + " frame " + std::to_string(f);
      for (const auto& renderer : renderers) {
        if (Status s = add_vehicle_samples(*renderer, teacher, *frame, where + " vehicle " + std::to_string(renderer->vehicle_id()), samples);
            !s.is_ok()) {
          return s;
        }
      }
      if (progress) progress(where);
    }
  }
  return samples;
}

}  // namespace actformer::training

#include "sim_harness/world_server/world_frames.h"

#include <algorithm>
#include <memory>

#include "sim_harness/replay/dataset_scene.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/world/world.h"

namespace actformer::sim {
namespace {

Result<WorldFrames> simulated_frames(const WorldFrameFlags& flags) {
  auto scenario = load_scenario(flags.scenario);
  if (!scenario.is_ok()) return scenario.status();
  if (flags.frames > 0) scenario->set_frames(flags.frames);
  if (flags.rate_hz > 0) scenario->set_rate_hz(flags.rate_hz);
  auto created = World::create(*scenario);
  if (!created.is_ok()) return created.status();
  auto world = std::make_shared<World>(std::move(created).value());
  WorldFrames out;
  out.frames = scenario->frames();
  out.rate_hz = scenario->rate_hz();
  out.description = "scenario '" + scenario->name() + "': " + std::to_string(out.frames) + " frames at " + std::to_string(out.rate_hz) + " Hz, " +
                    std::to_string(world->actors().size()) + " actors";
  out.make = [world](uint64_t frame) -> Result<msg::WorldState> {
    while (world->frame_id() < frame) world->step();
    return world->to_message();
  };
  return out;
}

Result<WorldFrames> recorded_frames(const WorldFrameFlags& flags) {
  auto scene = replay::DatasetScene::open(flags.dataset);
  if (!scene.is_ok()) return scene.status();
  std::shared_ptr<const replay::DatasetScene> opened = std::move(scene).value();
  WorldFrames out;
  out.frames = static_cast<int>(opened->scene().frame_count);
  if (flags.frames > 0) out.frames = std::min(out.frames, flags.frames);
  out.rate_hz = flags.rate_hz > 0 ? flags.rate_hz : opened->scenario().rate_hz();
  out.description = opened->describe() + " of " + flags.dataset.dir + "; publishing " + std::to_string(out.frames) + " frames at " +
                    std::to_string(out.rate_hz) + " Hz";
  out.make = [opened](uint64_t frame) { return opened->world_state(frame); };
  return out;
}

}  // namespace

Result<WorldFrames> world_frames(const WorldFrameFlags& flags) {
  return flags.dataset.enabled() ? recorded_frames(flags) : simulated_frames(flags);
}

}  // namespace actformer::sim

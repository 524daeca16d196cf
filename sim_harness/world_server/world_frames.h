#pragma once
// Where the world server's frames come from, chosen by its flags: the
// simulated World of --scenario, or with --dataset the recorded scene
// (replay::DatasetScene: the agents' poses and the annotations as actors).
// --frames and --rate override the scenario's or the scene's clock (a
// dataset's frames are at most the scene's).

#include <string>

#include "sim_harness/replay/dataset_flags.h"
#include "sim_harness/world_server/world_loop.h"

namespace actformer::sim {

struct WorldFrameFlags {
  std::string scenario;  // built-in name or .pbtxt path
  replay::DatasetFlags dataset;
  int frames = 0;        // 0: the scenario's (the scene's)
  double rate_hz = 0;    // 0: the scenario's (the dataset's)
};

struct WorldFrames {
  FrameMaker make;  // owns the World or the scene
  int frames = 0;
  double rate_hz = 0;
  std::string description;  // for the log: the scenario or the scene, frames, rate, actors
};

Result<WorldFrames> world_frames(const WorldFrameFlags& flags);

}  // namespace actformer::sim

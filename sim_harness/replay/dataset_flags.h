#pragma once
// The flags that point a process at a recorded dataset instead of the
// simulator: the world (its clock and ground truth), every vehicle process
// (its cameras) and the launcher take the same four, so each opens the same
// scene and derives the same scenario from it (dataset_scene.h).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace actformer::replay {

struct DatasetFlags {
  std::string dir;         // the dataset's root folder; empty: no dataset, the simulator runs
  std::string format;      // a datasets::DatasetFormat name
  std::string collection;  // V2X-Sim: the tables' version folder; OPV2V: the split (default: the format's)
  std::string scene;       // V2X-Sim "scene_5", OPV2V a scenario folder (default: the first scene)
  bool enabled() const { return !dir.empty(); }
  // The flags again, for a child process's command line.
  std::vector<std::string> to_args() const;
};

// --dataset, --format, --collection, --scene.
void add_dataset_flags(CLI::App& app, DatasetFlags& flags);

}  // namespace actformer::replay

#pragma once
// Runs the project's simulator (the world and the renderer the vehicles
// use: sim::SimulatedCameras, sensor effects included) over the first
// `frames` frames of a scenario and writes what every connected vehicle's
// cameras saw, its pose and calibration, and the frame's ground truth in a
// dataset's own layout (datasets/v2x_sim_writer.h, datasets/opv2v_writer.h).
// Connected vehicle k is V2X-Sim agent k + 1 and OPV2V cav k (its actor id);
// the file index of frame f is f (V2X-Sim) or 2 f (OPV2V, which steps by 2).
// Ground truth: every actor of the frame (OPV2V: vehicles only), the actor
// id as its instance.

#include <string>

#include "actformer/config/scenario.pb.h"
#include "common/core/status.h"
#include "datasets/dataset_format.h"
#include "datasets/recorded_dataset.h"
#include "sim_harness/world/world.h"

namespace actformer::datasets {

struct ExportOptions {
  DatasetFormat format = DatasetFormat::kV2xSim;
  std::string scenario;     // built-in name or .pbtxt path
  int frames = 1;
  std::string out;          // the dataset root
  bool png = false;         // V2X-Sim: lossless PNG instead of JPEG (OPV2V is always PNG)
  std::string collection;   // V2X-Sim version folder / OPV2V split; empty: the format's default
  int scene_number = 1;     // V2X-Sim: scene_<n>
  std::string scenario_folder = "2026_01_01_00_00_00";  // OPV2V: the scenario's folder
};

struct ExportSummary {
  int frames = 0, vehicles = 0, images = 0;
};

// Writes the export; errors name the option or file at fault.
Result<ExportSummary> export_scenario(const ExportOptions& options);

// The ground truth of a world frame as recorded boxes (instance: actor id).
std::vector<RecordedBox> recorded_boxes_of(const std::vector<sim::ActorBox>& actors);

}  // namespace actformer::datasets

// actformer_export: runs the simulator over a scenario and writes every
// connected vehicle's cameras, poses and calibration and the ground truth
// in a recorded dataset's own layout (docs/DATASETS.md), for the readers
// (V2xSimSource, Opv2vSource) and for other tools that open those formats.
//
//   actformer_export --format v2x-sim --scenario intersection --frames 100 --out runs/v2x-sim [--png]
//   actformer_export --format opv2v --scenario intersection --frames 50 --out runs/opv2v

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "datasets/export/scenario_export.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Write a simulated scenario as a V2X-Sim 2.0 or OPV2V dataset"};
  datasets::ExportOptions o;
  o.scenario = sim::kDefaultScenario;
  std::string format;
  app.add_option("--format", format, "dataset format: " + datasets::dataset_format_names())->required();
  app.add_option("--scenario", o.scenario, "built-in name or .pbtxt path");
  app.add_option("--frames", o.frames, "frames to write, from frame 0")->required();
  app.add_option("--out", o.out, "the dataset's root folder")->required();
  app.add_flag("--png", o.png, "V2X-Sim: lossless PNG images instead of JPEG, for exact round trips (OPV2V images are PNG anyway)");
  app.add_option("--collection", o.collection, "V2X-Sim: the tables' version folder (default v2.0-mini); OPV2V: the split (default test)");
  app.add_option("--scene-number", o.scene_number, "V2X-Sim: the scene is scene_<n>");
  app.add_option("--scenario-folder", o.scenario_folder, "OPV2V: the scenario's folder name");
  CLI11_PARSE(app, argc, argv);

  auto parsed = datasets::parse_dataset_format(format);
  if (!parsed.is_ok()) {
    spdlog::error("--format: {}", parsed.status().message());
    return 2;
  }
  o.format = *parsed;
  auto summary = datasets::export_scenario(o);
  if (!summary.is_ok()) {
    spdlog::error("{}", summary.status().message());
    return 1;
  }
  spdlog::info("wrote {} frames of {} vehicles ({} images) as {} to {}", summary->frames, summary->vehicles, summary->images,
               datasets::name_of(o.format), o.out);
  return 0;
}

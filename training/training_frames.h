#pragma once
// Training frames for the selector, made by the simulator: the scenario's
// world runs, every connected vehicle's rig is rendered through the
// backbone it is given, and for each chosen ego of a frame
//   - the query features are the ego's own (ego::query_features of its own
//     fused cameras, exactly what the ego's MlpSelector sees),
//   - each partner camera contributes its ego-to-image matrix and its R_hit
//     pairs, labelled with the oracle's gain (pair_oracle.h).
// Deterministic for a spec.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/status.h"
#include "actformer/config/record.pb.h"
#include "actformer/config/scenario.pb.h"
#include "common/features/feature_model.h"

namespace actformer::training {

struct PairExample {
  uint32_t cell = 0;    // column of TrainingFrame::queries
  uint32_t camera = 0;  // index into TrainingFrame::ego_to_image
  float gain = 0;       // the oracle's gain of asking this camera about this cell
  float prior = 0;      // the geometric prior's I for the pair (the ego's defaults), for comparison
};

struct TrainingFrame {
  std::string source;                      // "scenario seed frame ego", for logs
  Eigen::MatrixXf queries;                 // query_dim x grid cells
  std::vector<Eigen::Matrix4d> ego_to_image;  // per partner camera
  std::vector<PairExample> pairs;
};

struct FrameSpec {
  std::string scenario = "intersection";  // built-in name or .pbtxt path
  std::vector<uint64_t> seeds = {1};
  int cars = 0;            // connected vehicles (0: the scenario's)
  int frames = 20;         // world frames per seed
  int frame_step = 2;      // keep every n-th world frame
  int egos_per_frame = 5;  // the first n connected vehicles take turns as the ego
  int image_width = 0;     // 0: the scenario's
};

// Parses "name:seed,seed,...[:cars]", e.g. "intersection:101,102" or "scale:201:20".
Result<FrameSpec> parse_frame_spec(const std::string& text);
// The same, with the frames, frame step, vehicles per frame and image width of `shape`.
Result<FrameSpec> parse_frame_spec(const std::string& text, const FrameSpec& shape);

// The scenario of one seed of a spec: `base` with the seed, the spec's
// connected cars and image width.
config::Scenario scenario_for(const config::Scenario& base, const FrameSpec& spec, uint64_t seed);

// The frames of a spec, the vehicles' features made by `backbone` with
// `model` (sim_harness/sensors/vehicle_sensors.h); `progress` (optional)
// hears each finished world frame.
Result<std::vector<TrainingFrame>> make_training_frames(const FrameSpec& spec, const features::FeatureModel& model,
                                                        config::BackboneKind backbone,
                                                        const std::function<void(const std::string&)>& progress = {});

}  // namespace actformer::training

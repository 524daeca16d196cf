#pragma once
// What V2X-Sim 2.0's tables say about each scene, checked: its samples in
// order (first_sample_token, then next), and in every sample each agent's
// camera sample_data and the sample's annotations.
//
// Agents are told apart by the channel suffix `_id_<a>` (CAM_FRONT_id_1);
// agent 0 is the road-side unit, whose cameras are not read. Every other
// agent that has any sample_data in a scene must have at least one camera
// key frame in every sample of it ("agent without cameras" otherwise).
// A camera is a sensor of modality "camera"; its calibrated_sensor must
// carry a camera_intrinsic, its sample_data a positive width and height and
// a file that exists (`exists`, relative to the dataset root). Non-key
// frames are ignored, as the devkit ignores them for samples. An agent's
// cameras are in the order of the sensor table.

#include <functional>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "common/geometry/pinhole_camera.h"
#include "datasets/nuscenes_tables.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

struct V2xSimAgentFrame {
  uint32_t agent = 0;
  std::vector<std::size_t> cameras;  // rows of sample_data
};
struct V2xSimFrame {
  std::size_t sample = 0;                 // row of sample
  std::vector<V2xSimAgentFrame> agents;   // one per scene agent, ascending
  std::vector<std::size_t> annotations;   // rows of sample_annotation
};
struct V2xSimSceneIndex {
  RecordedScene scene;
  std::vector<V2xSimFrame> frames;
};

// A channel split into the camera's name and its agent: "CAM_FRONT_id_1" ->
// ("CAM_FRONT", 1); an error when there is no `_id_<digits>`.
struct AgentChannel {
  std::string name;
  uint32_t agent = 0;
};
Result<AgentChannel> split_agent_channel(const std::string& channel);

using FileExists = std::function<bool(const std::string& relative_path)>;
// `folder` names the table files in errors, as NuscenesTables::parse.
Result<std::vector<V2xSimSceneIndex>> index_v2x_sim(const NuscenesTables& tables, const std::string& folder, const FileExists& exists);

}  // namespace actformer::datasets

namespace actformer::datasets {

// The pinhole camera of a camera sample_data: its calibrated_sensor's
// intrinsic (no skew, last row 0 0 1) and mount (sensor -> ego, the
// vehicle_T_camera), its width and height; errors name the file and field.
Result<geometry::PinholeCamera> camera_of_sample_data(const NuscenesTables& tables, std::size_t sample_data, const std::string& folder);

}  // namespace actformer::datasets

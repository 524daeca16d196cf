#pragma once
// A camera's own feature map sampled at the pillar points of BEV cells, as
// semantic channels (semantic_layout.h): what the ego does with its own
// cameras, and what the selector's trainer does with any vehicle's cameras
// to learn which pairs are worth asking for.
//   - semantic maps (the simulated backbone) are sampled directly;
//   - maps of `model`'s C channels (a network) go through its decoder, the
//     transposed embedding;
//   - any other map is not sampled (nullopt), as is a camera that cannot be
//     projected or an empty cell list.

#include <optional>
#include <vector>

#include "common/features/feature_model.h"
#include "common/vehicle/camera_features.h"
#include "ego/psa_fusion.h"

namespace actformer::ego {

// cells ascending, ref_valid per cell (bit j: pillar point j valid); every
// score is 1. `car` is the car index the samples are fused as.
std::optional<CameraSamples> sample_camera(const geometry::BevGridSpec& grid, const vehicle::CameraFeatures& cam,
                                           const geometry::Mat4& world_T_vehicle, const geometry::Mat4& world_T_ego,
                                           const std::vector<uint32_t>& cells, const std::vector<uint8_t>& ref_valid,
                                           const features::FeatureModel& model, int car);

// Samples `model` decoded, each at its image point of `camera`, brought to
// the camera frame (features/object_frame.h); a ray-frame model's headings
// are axes, and the samples say so (CameraSamples::axial_heading).
void to_camera_frame(const features::FeatureModel& model, const geometry::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& points,
                     CameraSamples& samples);

}  // namespace actformer::ego

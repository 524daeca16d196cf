#pragma once
// The simulator's stand-in for a trained backbone: per-pixel features the
// way trained heads would produce them, from the render buffers and the
// ground truth. Because it reads ground truth it belongs to the simulator;
// nodes see its output only through a SensorSource (SimulatedSensors).
//
// Per feature pixel (a stride x stride block of image pixels) it finds the
// dominant visible actor and emits the semantic channels of
// semantic_layout.h: objectness of the actor's class (= its share of the
// block), surface depth, and the actor's centre, heading, size and visible
// fraction in the camera frame, premultiplied by objectness.
//
// Noise model (config::NoiseModel, all draws seeded by (noise seed, agent,
// frame, camera[, actor]) so runs repeat exactly):
// - centre depth error: the centre moves along its viewing ray by
//   N(0, sigma), sigma = depth_sigma_base_m + depth_sigma_per_m * range;
// - misses: an actor covering fewer than min_visible_feature_pixels feature
//   pixels is dropped with miss_probability_small; one whose visible pixels
//   are below min_visible_fraction of its projected outline is dropped with
//   miss_probability_hidden;
// - false positives: Poisson(false_positives_per_camera) blobs of 2 x 2
//   feature pixels with a random class, placed on the visible surface;
// - every semantic channel but the bias gets zero-mean uniform noise of
//   standard deviation feature_sigma.

#include <vector>

#include "common/features/feature_model.h"
#include "common/vehicle/camera_features.h"
#include "sim_harness/render/camera_buffers.h"
#include "sim_harness/world/world.h"

namespace actformer::sim {

struct RenderedCamera {
  uint32_t camera_id;
  std::string name;
  geometry::PinholeCamera camera;  // vehicle_T_camera is the mount
  geometry::Mat4 world_T_camera;
  const CameraBuffers* buffers;
};

struct RenderedFrame {
  uint32_t vehicle_id = 0;
  uint64_t frame_id = 0;
  std::vector<RenderedCamera> views;
  const std::vector<ActorBox>* actors = nullptr;  // ground truth
};

class SimulatedBackbone {
 public:
  explicit SimulatedBackbone(features::FeatureModel model) : model_(std::move(model)) {}
  Result<std::vector<vehicle::CameraFeatures>> run(const RenderedFrame& input) const;
  int stride() const { return model_.stride(); }

 private:
  vehicle::CameraFeatures run_camera(const RenderedFrame& input, const RenderedCamera& view) const;
  features::FeatureModel model_;
};

}  // namespace actformer::sim

#pragma once
// The default backbone: per-pixel features the way trained heads would
// produce them, from the render buffers and the ground truth.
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

#include "agent/backbone.h"
#include "common/features/feature_model.h"

namespace actformer::agent {

class SimulatedBackbone final : public Backbone {
 public:
  explicit SimulatedBackbone(features::FeatureModel model) : model_(std::move(model)) {}
  Result<std::vector<CameraFeatures>> run(const BackboneInput& input) override;
  int stride() const override { return model_.stride(); }
  int served_channels() const override { return model_.channels(); }

 private:
  CameraFeatures run_camera(const BackboneInput& input, const CameraView& view) const;
  features::FeatureModel model_;
};

}  // namespace actformer::agent

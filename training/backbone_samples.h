#pragma once
// Training samples for the image backbone, made by the simulator: for each
// seed of a FrameSpec the scenario's world runs, and at every kept frame
// each connected vehicle's rig is rendered as a camera sees it (appearance
// and sensor effects: VehicleRenderer::render_camera_images). The target
// of each camera image is the simulated backbone's output on the same
// render with its noise model off (teacher_model()): per feature pixel the
// 16 semantic channels of common/features/semantic_layout.h. Deterministic
// for a spec.

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/status.h"
#include "common/features/feature_model.h"
#include "common/geometry/pinhole_camera.h"
#include "training/training_frames.h"

namespace actformer::training {

struct BackboneSample {
  std::string source;         // "scenario seed frame vehicle camera", for logs
  cv::Mat bgr;                // CV_8UC3, the camera image
  geometry::PinholeCamera camera;  // its calibration (image size and intrinsics)
  std::vector<float> target;  // kSemanticChannels x height x width, channel-major
  int height = 0, width = 0;  // of the target: ceil(image / stride)
};

// The default simulated model with every noise term off: the teacher.
features::FeatureModel teacher_model();

// The samples of a spec: every `frame_step`-th of `frames` world frames,
// the first `egos_per_frame` connected vehicles (all if 0), every camera.
Result<std::vector<BackboneSample>> make_backbone_samples(const FrameSpec& spec,
                                                          const std::function<void(const std::string&)>& progress = {});

}  // namespace actformer::training

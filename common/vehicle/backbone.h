#pragma once
// A backbone turns one frame of camera images into feature maps, one per
// camera, in the cameras' order. It sees only what a real camera gives
// (images and calibration). OnnxBackbone runs an ONNX network; the
// simulator's backbone, which reads ground truth, is not a Backbone but a
// SensorSource of its own (sim_harness/sensors).

#include <vector>

#include "common/core/status.h"
#include "common/vehicle/camera_features.h"
#include "common/vehicle/camera_source.h"

namespace actformer::vehicle {

class Backbone {
 public:
  virtual ~Backbone() = default;
  virtual Result<std::vector<CameraFeatures>> run(const CameraFrame& frame) = 0;
};

}  // namespace actformer::vehicle

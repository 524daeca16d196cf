#pragma once
// A backbone turns one frame of camera renders into feature maps.
// Implementations: SimulatedBackbone (the default; from render buffers and
// ground truth, with a seeded noise model) and OnnxBackbone (an ONNX network
// on the RGB images through OpenCV's dnn module).

#include <vector>

#include "agent/camera_features.h"
#include "common/core/status.h"
#include "sim_harness/render/camera_buffers.h"
#include "sim_harness/world/world.h"

namespace actformer::agent {

struct CameraView {
  uint32_t camera_id;
  geometry::PinholeCamera camera;  // vehicle_T_camera is the mount
  geometry::Mat4 world_T_camera;
  const sim::CameraBuffers* buffers;
};

struct BackboneInput {
  uint32_t agent_id = 0;
  uint64_t frame_id = 0;
  std::vector<CameraView> views;
  const std::vector<sim::ActorBox>* actors = nullptr;  // ground truth, for the simulated backbone
};

class Backbone {
 public:
  virtual ~Backbone() = default;
  virtual Result<std::vector<CameraFeatures>> run(const BackboneInput& input) = 0;
  virtual int stride() const = 0;
  virtual int served_channels() const = 0;
};

}  // namespace actformer::agent

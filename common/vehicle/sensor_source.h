#pragma once
// The seam between a vehicle's sensors and the node logic. A node is told
// that frame f happened (a FrameTick) and asks its SensorSource for the
// feature frame of f: per-camera feature maps, calibration and the vehicle
// pose. Implementations: a camera source plus a backbone
// (BackboneSensorSource), the simulator's render plus simulated backbone
// (sim_harness/sensors), a dataset replay.
//
// capture() may be called from a worker thread other than the one that
// delivered the tick; implementations must be safe for that.

#include <cstdint>

#include "common/core/status.h"
#include "common/vehicle/camera_features.h"

namespace actformer::vehicle {

struct FrameTick {
  uint64_t frame_id = 0;
  uint64_t stamp_ns = 0;    // capture time on the shared clock
  bool last_frame = false;  // the run ends after this frame
  uint64_t run_id = 0;      // which run of frames (a restarted world starts another); echoed in FrameDone
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // The feature frame of tick.frame_id; an error if it cannot be produced.
  virtual Result<FrameFeatures> capture(const FrameTick& tick) = 0;
  // From now on (keep) or no longer, each frame it captures holds its
  // cameras' images (CameraFeatures::image), shared with the capture, not
  // copied: the images are made anyway, and a recorder downscales them
  // later, off the frame's critical path. A source without images keeps none.
  virtual void keep_images(bool keep) { (void)keep; }
};

}  // namespace actformer::vehicle

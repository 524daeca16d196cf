#pragma once
// What a real camera rig gives for one frame: each camera's image and
// calibration, and the vehicle's pose at capture. A CameraSource produces
// it for a frame tick; the simulator renders one, a dataset replay reads
// one from disk, a vehicle grabs one from its drivers.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/status.h"
#include "common/geometry/pinhole_camera.h"
#include "common/geometry/rigid_transform.h"
#include "common/vehicle/sensor_source.h"

namespace actformer::vehicle {

struct CameraImage {
  uint32_t camera_id = 0;
  std::string name;
  geometry::PinholeCamera camera;  // vehicle_T_camera is the mount
  cv::Mat bgr;                     // CV_8UC3, camera.width x camera.height
};

struct CameraFrame {
  uint64_t frame_id = 0;
  uint64_t capture_stamp_ns = 0;
  geometry::Mat4 world_T_vehicle = geometry::Mat4::Identity();
  std::vector<CameraImage> cameras;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The images of frame tick.frame_id; an error if that frame is unknown.
  virtual Result<CameraFrame> grab(const FrameTick& tick) = 0;
};

}  // namespace actformer::vehicle

#include "common/vehicle/backbone_sensor_source.h"

namespace actformer::vehicle {

Result<FrameFeatures> BackboneSensorSource::capture(const FrameTick& tick) {
  std::lock_guard lock(mutex_);
  auto images = cameras_->grab(tick);
  if (!images.is_ok()) return images.status();
  auto maps = backbone_->run(*images);
  if (!maps.is_ok()) return maps.status();
  FrameFeatures frame;
  frame.frame_id = images->frame_id;
  frame.capture_stamp_ns = images->capture_stamp_ns;
  frame.world_T_vehicle = images->world_T_vehicle;
  frame.cameras = std::move(maps).value();
  return frame;
}

}  // namespace actformer::vehicle

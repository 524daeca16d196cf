#include "common/vehicle/backbone_sensor_source.h"

#include "common/core/stopwatch.h"

namespace actformer::vehicle {

Result<FrameFeatures> BackboneSensorSource::capture(const FrameTick& tick) {
  std::lock_guard lock(mutex_);
  Stopwatch watch;
  auto images = cameras_->grab(tick);
  if (!images.is_ok()) return images.status();
  const double render_ms = watch.lap();
  auto maps = backbone_->run(*images);
  if (!maps.is_ok()) return maps.status();
  FrameFeatures frame;
  frame.timing = {render_ms, watch.lap()};
  frame.frame_id = images->frame_id;
  frame.capture_stamp_ns = images->capture_stamp_ns;
  frame.world_T_vehicle = images->world_T_vehicle;
  frame.cameras = std::move(maps).value();
  if (keep_images_) {
    for (std::size_t i = 0; i < frame.cameras.size() && i < images->cameras.size(); ++i) frame.cameras[i].image = images->cameras[i].bgr;
  }
  return frame;
}

void BackboneSensorSource::keep_images(bool keep) {
  std::lock_guard lock(mutex_);
  keep_images_ = keep;
}

}  // namespace actformer::vehicle

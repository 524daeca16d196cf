#pragma once
// A SensorSource from a CameraSource and a Backbone: grab the images of the
// frame, run the backbone, return the feature frame with the grab's pose
// and stamp. Both parts are owned; capture() serializes calls.

#include <memory>
#include <mutex>

#include "common/vehicle/backbone.h"
#include "common/vehicle/camera_source.h"
#include "common/vehicle/sensor_source.h"

namespace actformer::vehicle {

class BackboneSensorSource final : public SensorSource {
 public:
  BackboneSensorSource(std::unique_ptr<CameraSource> cameras, std::unique_ptr<Backbone> backbone)
      : cameras_(std::move(cameras)), backbone_(std::move(backbone)) {}
  Result<FrameFeatures> capture(const FrameTick& tick) override;
  void keep_images(bool keep) override;

 private:
  std::mutex mutex_;
  std::unique_ptr<CameraSource> cameras_;
  std::unique_ptr<Backbone> backbone_;
  bool keep_images_ = false;
};

}  // namespace actformer::vehicle

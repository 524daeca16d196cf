#pragma once
// One capture per frame for every node of a vehicle process. A vehicle that
// is both an agent and an ego is told of each frame twice (a tick per
// node); both nodes ask for the frame's features, and the render and the
// backbone must run once. SharedCapture wraps the vehicle's SensorSource:
// the first capture() of a frame runs the source, every later one of the
// same frame (same run) gets a copy of that result, waiting for it if it is
// still being made. A failed capture is shared like a good one.
//
// Bounded: the results of the last `keep_frames` frames are kept. A frame
// older than all of them is captured again (and counted). Thread-safe.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>

#include "common/vehicle/sensor_source.h"

namespace actformer::vehicle {

class SharedCapture final : public SensorSource {
 public:
  explicit SharedCapture(std::shared_ptr<SensorSource> source, std::size_t keep_frames = 4);

  Result<FrameFeatures> capture(const FrameTick& tick) override;
  void keep_images(bool keep) override { source_->keep_images(keep); }

  uint64_t captures() const;  // times the source ran
  uint64_t shared() const;    // captures answered from another node's
  uint64_t recaptured() const;  // frames asked for after they left the window

 private:
  struct Entry {
    uint64_t run_id = 0, frame_id = 0;
    bool ready = false;
    std::optional<Result<FrameFeatures>> result;
  };
  std::shared_ptr<Entry> find(const FrameTick& tick) const;  // under mutex_

  std::shared_ptr<SensorSource> source_;
  const std::size_t keep_frames_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::shared_ptr<Entry>> entries_;  // oldest first
  uint64_t captures_ = 0, shared_ = 0, recaptured_ = 0;
};

}  // namespace actformer::vehicle

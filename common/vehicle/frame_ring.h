#pragma once
// The last `capacity` frames of features, newest last. Thread-safe; frames
// are shared immutable snapshots, so a request keeps its frame alive while
// being served even if the ring moves on. Pushing a frame whose id is not
// newer than the newest held (a world restart) empties the ring first.

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "common/vehicle/camera_features.h"

namespace actformer::vehicle {

class FrameRing {
 public:
  explicit FrameRing(std::size_t capacity) : capacity_(capacity) {}

  void push(std::shared_ptr<const FrameFeatures> frame);
  std::shared_ptr<const FrameFeatures> find(uint64_t frame_id) const;
  // Oldest and newest frame ids held, if any.
  std::optional<std::pair<uint64_t, uint64_t>> span() const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<const FrameFeatures>> frames_;
};

}  // namespace actformer::vehicle

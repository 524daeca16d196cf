#include "common/vehicle/frame_ring.h"

namespace actformer::vehicle {

void FrameRing::push(std::shared_ptr<const FrameFeatures> frame) {
  std::lock_guard lock(mutex_);
  // A frame id not newer than the newest held: the world restarted. Old
  // frames must not answer for new ones with the same id.
  if (!frames_.empty() && frame->frame_id <= frames_.back()->frame_id) frames_.clear();
  frames_.push_back(std::move(frame));
  while (frames_.size() > capacity_) frames_.pop_front();
}

std::shared_ptr<const FrameFeatures> FrameRing::find(uint64_t frame_id) const {
  std::lock_guard lock(mutex_);
  for (const auto& frame : frames_) {
    if (frame->frame_id == frame_id) return frame;
  }
  return nullptr;
}

std::optional<std::pair<uint64_t, uint64_t>> FrameRing::span() const {
  std::lock_guard lock(mutex_);
  if (frames_.empty()) return std::nullopt;
  return std::pair{frames_.front()->frame_id, frames_.back()->frame_id};
}

}  // namespace actformer::vehicle

#include "sim_harness/sensors/world_history.h"

namespace actformer::sim {

WorldHistory::Push WorldHistory::push(std::shared_ptr<const WorldFrame> frame) {
  std::lock_guard lock(mutex_);
  const bool same_run = !frames_.empty() && frames_.back()->run_id == frame->run_id;
  for (const auto& held : frames_) {
    if (same_run && held->frame_id == frame->frame_id) return Push::kDuplicate;
  }
  const bool restart = !frames_.empty() && (!same_run || frame->frame_id <= frames_.back()->frame_id);
  if (restart) frames_.clear();
  frames_.push_back(std::move(frame));
  while (frames_.size() > capacity_) frames_.pop_front();
  return restart ? Push::kRestarted : Push::kStored;
}

std::shared_ptr<const WorldFrame> WorldHistory::find(uint64_t frame_id) const {
  std::lock_guard lock(mutex_);
  for (const auto& frame : frames_) {
    if (frame->frame_id == frame_id) return frame;
  }
  return nullptr;
}

}  // namespace actformer::sim

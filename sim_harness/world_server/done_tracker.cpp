#include "sim_harness/world_server/done_tracker.h"

#include <algorithm>
#include <chrono>

namespace actformer::sim {

void DoneTracker::report(uint64_t frame, uint64_t run_id) {
  std::lock_guard lock(mutex_);
  if (run_id != run_id_) {
    ++stale_;
    return;
  }
  if (!done_ || frame > *done_) done_ = frame;
  cv_.notify_all();
}

bool DoneTracker::wait(uint64_t frame, double timeout_s, const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  std::unique_lock lock(mutex_);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!(done_ && *done_ >= frame)) {
    if ((stop && stop()) || Clock::now() >= deadline) return false;
    cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(50)));
  }
  return true;
}

uint64_t DoneTracker::stale() {
  std::lock_guard lock(mutex_);
  return stale_;
}

}  // namespace actformer::sim

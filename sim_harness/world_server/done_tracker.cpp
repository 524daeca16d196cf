#include "sim_harness/world_server/done_tracker.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

namespace actformer::sim {

DoneTracker::DoneTracker(uint64_t run_id, std::vector<uint32_t> egos) : run_id_(run_id) {
  for (uint32_t ego : egos) done_[ego] = std::nullopt;
}

void DoneTracker::report(uint32_t ego_id, uint64_t frame, uint64_t run_id) {
  std::lock_guard lock(mutex_);
  if (run_id != run_id_) {
    ++stale_;
    return;
  }
  const auto it = done_.find(ego_id);
  if (it == done_.end()) {
    ++unexpected_;
    return;
  }
  if (!it->second || frame > *it->second) it->second = frame;
  gone_.erase(ego_id);
  cv_.notify_all();
}

std::vector<uint32_t> DoneTracker::late(uint64_t frame) const {
  std::vector<uint32_t> egos;
  for (const auto& [ego, done] : done_) {
    if (!(done && *done >= frame) && !gone_.count(ego)) egos.push_back(ego);
  }
  return egos;
}

std::vector<uint32_t> DoneTracker::wait(uint64_t frame, double timeout_s, const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  std::unique_lock lock(mutex_);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::vector<uint32_t> left = late(frame);
  while (!left.empty() && !(stop && stop()) && Clock::now() < deadline) {
    cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(50)));
    if (present_) {
      lock.unlock();
      const std::vector<std::string> present = present_();
      lock.lock();
      note_departures(present);
    }
    left = late(frame);
  }
  return left;
}

void DoneTracker::note_departures(const std::vector<std::string>& present) {
  for (const auto& [ego, done] : done_) {
    const bool here = std::find(present.begin(), present.end(), "ego_" + std::to_string(ego)) != present.end();
    if (done && !here && !gone_.count(ego)) {
      gone_.insert(ego);
      spdlog::warn("ego_{} left the run after frame {}: not waited for until it reports again", ego, *done);
    }
  }
}

std::vector<uint32_t> DoneTracker::gone() {
  std::lock_guard lock(mutex_);
  return {gone_.begin(), gone_.end()};
}

uint64_t DoneTracker::stale() {
  std::lock_guard lock(mutex_);
  return stale_;
}

uint64_t DoneTracker::unexpected() {
  std::lock_guard lock(mutex_);
  return unexpected_;
}

std::vector<uint32_t> egos_named_in(const std::vector<std::string>& nodes) {
  std::vector<uint32_t> egos;
  for (const std::string& node : nodes) {
    const std::string digits = node.rfind("ego_", 0) == 0 ? node.substr(4) : "";
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    egos.push_back(static_cast<uint32_t>(std::stoul(digits)));
  }
  return egos;
}

void resolve_waits(std::vector<uint32_t>& egos, std::vector<std::string>& wait_for, bool lockstep) {
  if (egos.empty()) egos = egos_named_in(wait_for);
  if (egos.empty()) egos = {0};
  if (lockstep && wait_for.empty()) {
    for (uint32_t ego : egos) wait_for.push_back("ego_" + std::to_string(ego));
  }
}

}  // namespace actformer::sim

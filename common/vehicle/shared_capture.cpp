#include "common/vehicle/shared_capture.h"

namespace actformer::vehicle {

SharedCapture::SharedCapture(std::shared_ptr<SensorSource> source, std::size_t keep_frames)
    : source_(std::move(source)), keep_frames_(keep_frames == 0 ? 1 : keep_frames) {}

std::shared_ptr<SharedCapture::Entry> SharedCapture::find(const FrameTick& tick) const {
  for (const auto& entry : entries_) {
    if (entry->run_id == tick.run_id && entry->frame_id == tick.frame_id) return entry;
  }
  return nullptr;
}

Result<FrameFeatures> SharedCapture::capture(const FrameTick& tick) {
  std::unique_lock lock(mutex_);
  if (std::shared_ptr<Entry> entry = find(tick)) {
    ready_.wait(lock, [&entry] { return entry->ready; });
    ++shared_;
    return *entry->result;
  }
  const bool seen_before = !entries_.empty() && entries_.front()->run_id == tick.run_id && tick.frame_id < entries_.front()->frame_id;
  recaptured_ += seen_before ? 1 : 0;
  auto entry = std::make_shared<Entry>();
  entry->run_id = tick.run_id;
  entry->frame_id = tick.frame_id;
  entries_.push_back(entry);
  while (entries_.size() > keep_frames_) entries_.pop_front();  // a waiter holds its own reference
  ++captures_;
  lock.unlock();
  Result<FrameFeatures> result = source_->capture(tick);
  lock.lock();
  entry->result.emplace(result);
  entry->ready = true;
  ready_.notify_all();
  return result;
}

uint64_t SharedCapture::captures() const {
  std::lock_guard lock(mutex_);
  return captures_;
}

uint64_t SharedCapture::shared() const {
  std::lock_guard lock(mutex_);
  return shared_;
}

uint64_t SharedCapture::recaptured() const {
  std::lock_guard lock(mutex_);
  return recaptured_;
}

}  // namespace actformer::vehicle

#include "ego/first_result_per_frame.h"

namespace actformer::ego {

void FirstResultPerFrame::on_frame(const FrameResult& result, config::FrameRecord& record) {
  const uint64_t id = result.detections.frame_id();
  if (!seen_.insert(id).second) {
    ++repeated_;
    return;
  }
  if (seen_.size() > capacity_) seen_.erase(seen_.begin());
  for (const std::shared_ptr<FrameObserver>& o : observers_) o->on_frame(result, record);
}

}  // namespace actformer::ego

#pragma once
// Observers that see each frame id once: a FrameObserver in front of the
// grader, the recorder and the recording that forwards a frame's result only
// the first time its frame id finishes. A world restarted without resuming
// runs its frames again from 0 under a new run id; the ego still answers
// them (FrameDone, so the lockstep goes on), but records, grading and
// recordings never count a frame id twice. Those it holds back are counted.
// Memory is bounded: at most `capacity` ids are remembered, the lowest
// forgotten first.

#include <cstdint>
#include <memory>
#include <set>
#include <vector>

#include "ego/frame_observer.h"

namespace actformer::ego {

class FirstResultPerFrame final : public FrameObserver {
 public:
  explicit FirstResultPerFrame(std::vector<std::shared_ptr<FrameObserver>> observers, std::size_t capacity = 1 << 20)
      : observers_(std::move(observers)), capacity_(capacity) {}
  void on_frame(const FrameResult& result, config::FrameRecord& record) override;
  uint64_t repeated() const { return repeated_; }

 private:
  std::vector<std::shared_ptr<FrameObserver>> observers_;
  std::size_t capacity_;
  std::set<uint64_t> seen_;
  uint64_t repeated_ = 0;
};

}  // namespace actformer::ego

#pragma once
// The newest frame the ego reported done in this world's run. FrameDone is
// transient-local, so a restarted world hears the FrameDones of its earlier
// run; their run id tells them apart, and they are counted as stale.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>

namespace actformer::sim {

class DoneTracker {
 public:
  explicit DoneTracker(uint64_t run_id) : run_id_(run_id) {}
  // A FrameDone of `frame` from the run `run_id` (any thread).
  void report(uint64_t frame, uint64_t run_id);
  // True once `frame` is done; false on timeout or when `stop` says so (polled every 50 ms).
  bool wait(uint64_t frame, double timeout_s, const std::function<bool()>& stop);
  uint64_t stale();

 private:
  const uint64_t run_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<uint64_t> done_;
  uint64_t stale_ = 0;
};

}  // namespace actformer::sim

#pragma once
// The newest frame each ego reported done in this world's run, for the
// lockstep: a frame ends when every ego the world was told about is done
// with it. FrameDone is transient-local, so a restarted world hears the
// FrameDones of its earlier run; their run id tells them apart, and they
// are counted as stale. A FrameDone of an ego the world was not told about
// is counted too (`unexpected`), and changes nothing. Memory is bounded by
// the egos it was told about.
//
// An ego that left the run (it reported frames before, and its FrameDone
// writer is no longer matched: killed, crashed) is not waited for until it
// reports again, so the other egos' frames go on at their own pace.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace actformer::sim {

class DoneTracker {
 public:
  // `egos`: the ego ids every frame waits for (none: nobody is waited for).
  DoneTracker(uint64_t run_id, std::vector<uint32_t> egos);
  // The nodes whose FrameDone writers the world has matched now (polled while waiting).
  using Present = std::function<std::vector<std::string>()>;
  void watch_presence(Present present) { present_ = std::move(present); }
  // A FrameDone of `frame` from ego `ego_id` in the run `run_id` (any thread).
  void report(uint32_t ego_id, uint64_t frame, uint64_t run_id);
  // The egos not done with `frame` when every one is (empty), the timeout
  // passed, or `stop` said so (polled every 50 ms).
  std::vector<uint32_t> wait(uint64_t frame, double timeout_s, const std::function<bool()>& stop);
  uint64_t stale();
  uint64_t unexpected();
  std::vector<uint32_t> gone();  // egos that left and did not come back

 private:
  std::vector<uint32_t> late(uint64_t frame) const;  // under mutex_
  void note_departures(const std::vector<std::string>& present);  // under mutex_

  const uint64_t run_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<uint32_t, std::optional<uint64_t>> done_;  // by ego: the newest frame done
  std::set<uint32_t> gone_;  // egos that left the run
  Present present_;
  uint64_t stale_ = 0, unexpected_ = 0;
};

// The ids K of the names "ego_K" among `nodes`, in order.
std::vector<uint32_t> egos_named_in(const std::vector<std::string>& nodes);
// The world's defaults: no --egos means the egos of --wait-for, else ego 0;
// in lockstep, no --wait-for means those egos.
void resolve_waits(std::vector<uint32_t>& egos, std::vector<std::string>& wait_for, bool lockstep);

}  // namespace actformer::sim

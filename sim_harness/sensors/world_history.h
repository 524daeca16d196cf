#pragma once
// The recent frames of the simulated world, by frame id, shared by the parts
// of one process that read ground truth (the simulated sensors, the grader).
// Thread-safe; frames are immutable snapshots.
//
// Bounded: at most `capacity` frames, the newest by arrival. A frame id that
// is not newer than the newest one held means the world restarted (or a
// stale sample): the history is cleared before the frame is stored, so old
// frames of an earlier run never answer for new ones.

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "sim_harness/world/world.h"

namespace actformer::sim {

struct WorldFrame {
  uint64_t frame_id = 0;
  uint64_t sim_time_ns = 0;
  uint64_t run_id = 0;           // the world server's run; another run is a restart
  std::vector<ActorBox> actors;  // index = actor id
};

class WorldHistory {
 public:
  explicit WorldHistory(std::size_t capacity = 16) : capacity_(capacity == 0 ? 1 : capacity) {}

  enum class Push { kStored, kRestarted, kDuplicate };
  // Stores the frame (kRestarted: the history was reset first, because the
  // frame ids went back or the run id changed); a frame id already held for
  // the same run is not stored again (kDuplicate).
  Push push(std::shared_ptr<const WorldFrame> frame);
  std::shared_ptr<const WorldFrame> find(uint64_t frame_id) const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<const WorldFrame>> frames_;
};

}  // namespace actformer::sim

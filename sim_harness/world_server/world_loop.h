#pragma once
// The world server's frames: publish WorldState of every frame of the
// scenario, at its rate, or in lockstep (the next frame only once every ego
// reported this one done, or after lockstep_timeout_s, which is logged and
// counted). Every frame carries the run id FrameDones are matched against.

#include <cstdint>
#include <functional>
#include <string>

#include "common/pubsub/bus.h"
#include "common/pubsub/messages.h"
#include "sim_harness/world_server/done_tracker.h"
#include "sim_harness/world_server/start_gate.h"

namespace actformer::sim {

struct WorldLoopOptions {
  bool lockstep = false;
  double lockstep_timeout_s = 10;
  uint64_t run_id = 0;
  uint64_t start_frame = 0;   // the first frame to publish (a resumed run's next one)
  std::string progress_path;  // non-empty: the progress is written here after every frame (world_progress.h)
  std::function<bool()> stop;
};

// Waits at `gate` until every frame path matched (logged with the time it
// took) or timeout_s passed (logged, naming every path still missing).
void wait_at_gate(StartGate& gate, const std::function<WorldEnds()>& world_ends, double timeout_s,
                  const std::function<bool()>& stop);

// Frame `frame` of the run (0, 1, ... in order), without run id and last_frame.
using FrameMaker = std::function<Result<msg::WorldState>(uint64_t frame)>;

// Publishes frames start_frame..frames-1 at rate_hz (or in lockstep), each with the
// run id and last_frame set; a frame the maker fails on ends the run
// early (logged). The number of lockstep timeouts.
int publish_frames(const FrameMaker& make, int frames, double rate_hz, pubsub::Publisher<msg::WorldState>& publisher, DoneTracker& done,
                   const WorldLoopOptions& options);

}  // namespace actformer::sim

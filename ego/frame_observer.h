#pragma once
// What happens to a finished frame after the ego published its Detections:
// observers run in order on the ego's thread and may add to the frame's
// record before the next one sees it (a grader adds ground truth, then a
// recorder writes the record and pictures). The ego itself needs none.

#include <vector>

#include "actformer/config/record.pb.h"
#include "common/geometry/bev_grid.h"
#include "common/pubsub/messages.h"
#include "ego/frame_state.h"
#include "ego/psa_fusion.h"
#include "ego/selection.h"

namespace actformer::ego {

struct FrameResult {
  const geometry::BevGridSpec& grid;
  const msg::Detections& detections;               // exactly what was published
  const std::vector<FusedCell>& fused;
  const std::vector<CameraSelection>& selections;  // the partners' cameras
  const FrameState& frame;  // the tick, the ego's own frame and pose, the partners' poses
};

class FrameObserver {
 public:
  virtual ~FrameObserver() = default;
  virtual void on_frame(const FrameResult& result, config::FrameRecord& record) = 0;
};

}  // namespace actformer::ego

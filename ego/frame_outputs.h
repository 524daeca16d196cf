#pragma once
// The ego's per-frame outputs, built from the finished FrameState:
//   own_samples: the ego's own cameras sampled at every cell they hit, as
//     semantic channels: semantic maps (the simulated backbone) directly,
//     maps of the own model's C channels (a network) through its decoder;
//   detections_message: the boxes as the Detections topic carries them;
//   build_record: the FrameRecord without ground truth (partners and their
//     outcomes, N_ori / N_act, bytes of the frame by topic and peer,
//     latencies, detections). A grader adds the ground truth later.

#include <map>
#include <string>
#include <vector>

#include "actformer/config/record.pb.h"
#include "common/accounting/bandwidth_meter.h"
#include "common/features/feature_model.h"
#include "common/pubsub/messages.h"
#include "ego/bev_box.h"
#include "ego/frame_state.h"

namespace actformer::ego {

std::vector<CameraSamples> own_samples(const geometry::BevGridSpec& grid, const FrameState& frame,
                                       const features::FeatureModel& own_model);

msg::Detections detections_message(uint32_t ego_id, uint64_t frame_id, const std::vector<BevBox>& boxes);
// The boxes of a Detections message (what a grader reads).
std::vector<BevBox> boxes_of(const msg::Detections& detections);
config::Box to_record(const BevBox& box, bool visible);

struct RecordInputs {
  Mode mode = config::MODE_ACTIVE;
  config::SelectorKind selector = config::SELECTOR_LEARNED;  // recorded in active mode
  const std::vector<uint32_t>* partners = nullptr;
  bool asks_partners = true;  // false in single mode: no partner entries
  const std::vector<BevBox>* boxes = nullptr;
  std::map<accounting::TrafficKey, accounting::TrafficCount> bytes;
  double fusion_ms = 0, head_ms = 0;
  double middleware_ms = 0;  // selection start -> fusion done
  double total_ms = 0;
};
config::FrameRecord build_record(const FrameState& frame, const RecordInputs& in);

}  // namespace actformer::ego

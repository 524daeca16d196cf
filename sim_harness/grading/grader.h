#pragma once
// Grades the ego against the simulator's ground truth, on the simulator's
// side of the seam: a FrameObserver that main() wires into the ego process.
// From what the ego published (the Detections of the frame) and the
// WorldState of that frame (the WorldHistory the WorldFeed fills) it
//   - lists the ground-truth boxes in the ego's BEV range, in the ego frame;
//   - marks each visible when it covers at least 3 pixels, at quarter
//     resolution, in some camera of some connected vehicle;
//   - adds them to the frame's record (ground_truth) and to an AP evaluator.
// A frame missing from the history is counted and left ungraded.

#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "actformer/config/scenario.pb.h"
#include "ego/frame_observer.h"
#include "sim_harness/grading/evaluation.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/sensors/world_history.h"

namespace actformer::grading {

// The ground-truth boxes of a frame whose centre lies in the BEV range, in
// the frame of connected vehicle `ego_id`; visible iff the actor's id is in
// `visible` (the Grader's targets; the selector's trainer passes none).
std::vector<GroundTruthBox> ground_truth_in_range(const sim::WorldFrame& frame, uint32_t ego_id, const geometry::BevGridSpec& grid,
                                                  const std::set<uint32_t>& visible = {});

class Grader final : public ego::FrameObserver {
 public:
  Grader(const config::Scenario& scenario, uint32_t ego_id, std::shared_ptr<const sim::WorldHistory> history);
  void on_frame(const ego::FrameResult& result, config::FrameRecord& record) override;

  // Ground truth of one frame, seen from the ego.
  std::vector<GroundTruthBox> ground_truth(const sim::WorldFrame& frame, const geometry::BevGridSpec& grid) const;
  const ApEvaluator& evaluator() const { return evaluator_; }
  uint64_t ungraded_frames() const { return ungraded_; }

 private:
  std::set<uint32_t> visible_actors(const sim::WorldFrame& frame) const;

  uint32_t ego_id_;
  int connected_;
  std::shared_ptr<const sim::WorldHistory> history_;
  sim::Town town_;
  sim::SceneRenderer renderer_;
  std::vector<geometry::PinholeCamera> small_rig_;  // the rig at quarter resolution
  ApEvaluator evaluator_;
  uint64_t ungraded_ = 0;
};

// The grader's results as the ego's stats JSON keys: ap50, ap70,
// ap50_visible, ap70_visible, ap50_pedestrian, gt_vehicles,
// gt_vehicles_visible, ungraded_frames.
nlohmann::json grader_stats(const Grader& grader);

}  // namespace actformer::grading

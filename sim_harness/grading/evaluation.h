#pragma once
// Average precision at BEV rotated IoU thresholds, all-point interpolated
// (the area under the precision envelope at every recall step), accumulated
// over frames.
//
// Rules: only ground-truth boxes whose centre lies inside the BEV range
// count. Vehicles (car and truck) form one category; detections and ground
// truth are matched greedily by score within a frame, each ground-truth box
// at most once, to the unmatched box of the same category with the highest
// IoU at or above the threshold; everything else is a false positive. A
// ground-truth box is "visible" when some camera of some connected vehicle
// sees enough of it (decided by the caller); AP is reported over all boxes
// and over visible boxes only, where detections matched to an invisible box
// are ignored rather than counted as false positives.

#include <vector>

#include "ego/bev_box.h"

namespace actformer::grading {

using ego::BevBox;
using ego::GroundTruthBox;

enum class Category { kVehicle = 0, kPedestrian = 1, kCyclist = 2 };
Category category_of(int object_class);


class ApEvaluator {
 public:
  explicit ApEvaluator(std::vector<double> thresholds = {0.5, 0.7}) : thresholds_(std::move(thresholds)), stats_(thresholds_.size()) {}

  void add_frame(const std::vector<BevBox>& detections, const std::vector<GroundTruthBox>& truth);
  // AP at threshold index t for one category; visible_only drops invisible ground truth.
  double average_precision(std::size_t t, Category category, bool visible_only) const;
  std::size_t ground_truth_count(Category category, bool visible_only) const;

 private:
  struct Hit {
    float score;
    bool tp;
    bool ignore_if_visible_only;
  };
  struct Stats {
    std::vector<Hit> hits[3];
    std::size_t gt[3] = {0, 0, 0};
    std::size_t gt_visible[3] = {0, 0, 0};
  };
  std::vector<double> thresholds_;
  std::vector<Stats> stats_;
};

// All-point interpolated AP of detections sorted by descending score.
double all_point_ap(const std::vector<std::pair<float, bool>>& scored_tp, std::size_t ground_truth);

}  // namespace actformer::grading

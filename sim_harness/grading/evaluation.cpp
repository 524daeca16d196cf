#include "sim_harness/grading/evaluation.h"

#include <algorithm>

namespace actformer::grading {

Category category_of(int object_class) {
  switch (object_class) {
    case 2: return Category::kPedestrian;
    case 3: return Category::kCyclist;
    default: return Category::kVehicle;
  }
}

double all_point_ap(const std::vector<std::pair<float, bool>>& scored_tp, std::size_t ground_truth) {
  if (ground_truth == 0) return 0;
  std::vector<std::pair<float, bool>> sorted = scored_tp;
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> recall, precision;
  std::size_t tp = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    tp += sorted[i].second;
    recall.push_back(double(tp) / ground_truth);
    precision.push_back(double(tp) / (i + 1));
  }
  // Precision envelope from the right, then area over the recall steps.
  for (std::size_t i = precision.size(); i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double ap = 0, previous_recall = 0;
  for (std::size_t i = 0; i < recall.size(); ++i) {
    ap += (recall[i] - previous_recall) * precision[i];
    previous_recall = recall[i];
  }
  return ap;
}

void ApEvaluator::add_frame(const std::vector<BevBox>& detections, const std::vector<GroundTruthBox>& truth) {
  std::vector<const BevBox*> order;
  for (const BevBox& d : detections) order.push_back(&d);
  std::stable_sort(order.begin(), order.end(), [](const BevBox* a, const BevBox* b) { return a->score > b->score; });
  for (std::size_t t = 0; t < thresholds_.size(); ++t) {
    Stats& s = stats_[t];
    for (const GroundTruthBox& g : truth) {
      const int c = static_cast<int>(category_of(g.box.object_class));
      ++s.gt[c];
      s.gt_visible[c] += g.visible;
    }
    std::vector<bool> matched(truth.size(), false);
    for (const BevBox* d : order) {
      const Category category = category_of(d->object_class);
      int best = -1;
      double best_iou = thresholds_[t];
      for (std::size_t i = 0; i < truth.size(); ++i) {
        if (matched[i] || category_of(truth[i].box.object_class) != category) continue;
        const double iou = bev_iou(*d, truth[i].box);
        if (iou >= best_iou) {
          best_iou = iou;
          best = static_cast<int>(i);
        }
      }
      if (best >= 0) matched[best] = true;
      const bool ignore = best >= 0 && !truth[best].visible;
      s.hits[static_cast<int>(category)].push_back({d->score, best >= 0, ignore});
    }
  }
}

double ApEvaluator::average_precision(std::size_t t, Category category, bool visible_only) const {
  const Stats& s = stats_.at(t);
  const int c = static_cast<int>(category);
  std::vector<std::pair<float, bool>> scored;
  for (const Hit& h : s.hits[c]) {
    if (visible_only && h.ignore_if_visible_only) continue;
    scored.emplace_back(h.score, h.tp);
  }
  return all_point_ap(scored, visible_only ? s.gt_visible[c] : s.gt[c]);
}

std::size_t ApEvaluator::ground_truth_count(Category category, bool visible_only) const {
  const Stats& s = stats_.at(0);
  const int c = static_cast<int>(category);
  return visible_only ? s.gt_visible[c] : s.gt[c];
}

}  // namespace actformer::grading

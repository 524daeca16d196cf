#pragma once
// A 3D box in the ego frame as the head and the evaluator see it, and the
// BEV rotated IoU between two of them (cv::rotatedRectangleIntersection).

#include <Eigen/Core>

namespace actformer::ego {

struct BevBox {
  int object_class = 0;  // features::kObj* index
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  Eigen::Vector3f size = Eigen::Vector3f::Zero();  // length, width, height
  float yaw = 0;
  float score = 1;
};

// A reference box (ground truth, from a grader) and whether some connected
// vehicle sees it.
struct GroundTruthBox {
  BevBox box;
  bool visible = true;
};

// Intersection over union of the boxes' footprints (0 when either is empty).
double bev_iou(const BevBox& a, const BevBox& b);

}  // namespace actformer::ego

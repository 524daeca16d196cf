#include "ego/bev_box.h"

#include <opencv2/imgproc.hpp>

namespace actformer::ego {
namespace {

cv::RotatedRect footprint(const BevBox& b) {
  return {cv::Point2f(b.center.x(), b.center.y()), cv::Size2f(b.size.x(), b.size.y()), b.yaw * 57.29577951308232f};
}

}  // namespace

double bev_iou(const BevBox& a, const BevBox& b) {
  const double area_a = double(a.size.x()) * a.size.y(), area_b = double(b.size.x()) * b.size.y();
  if (!(area_a > 0) || !(area_b > 0)) return 0;
  std::vector<cv::Point2f> overlap;
  if (cv::rotatedRectangleIntersection(footprint(a), footprint(b), overlap) == cv::INTERSECT_NONE || overlap.size() < 3) return 0;
  std::vector<cv::Point2f> hull;
  cv::convexHull(overlap, hull);
  const double inter = cv::contourArea(hull);
  return inter / (area_a + area_b - inter);
}

}  // namespace actformer::ego

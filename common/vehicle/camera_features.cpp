#include "common/vehicle/camera_features.h"

#include <opencv2/imgproc.hpp>

namespace actformer::vehicle {

cv::Mat kept_image(const cv::Mat& bgr, int max_width) {
  if (bgr.empty() || max_width <= 0) return {};
  if (bgr.cols <= max_width) return bgr.clone();
  cv::Mat small;
  const double scale = static_cast<double>(max_width) / bgr.cols;
  cv::resize(bgr, small, {}, scale, scale, cv::INTER_AREA);
  return small;
}


std::vector<float> CameraFeatures::serve(const std::vector<float>& map_vectors, std::size_t n) const {
  if (!embedding) return map_vectors;
  std::vector<float> served(n * embedding->rows());
  using ColMajor = Eigen::Map<const Eigen::MatrixXf>;
  Eigen::Map<Eigen::MatrixXf>(served.data(), embedding->rows(), static_cast<Eigen::Index>(n)) =
      *embedding * ColMajor(map_vectors.data(), map.channels, static_cast<Eigen::Index>(n));
  return served;
}

}  // namespace actformer::vehicle

#include "common/vehicle/camera_features.h"


namespace actformer::vehicle {

std::vector<float> CameraFeatures::serve(const std::vector<float>& map_vectors, std::size_t n) const {
  if (!embedding) return map_vectors;
  std::vector<float> served(n * embedding->rows());
  using ColMajor = Eigen::Map<const Eigen::MatrixXf>;
  Eigen::Map<Eigen::MatrixXf>(served.data(), embedding->rows(), static_cast<Eigen::Index>(n)) =
      *embedding * ColMajor(map_vectors.data(), map.channels, static_cast<Eigen::Index>(n));
  return served;
}

}  // namespace actformer::vehicle

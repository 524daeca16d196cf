#include "common/codec/projection.h"

namespace actformer::codec {

std::vector<float> project(const Eigen::MatrixXf& p, const std::vector<float>& vectors, std::size_t n) {
  std::vector<float> out(n * static_cast<std::size_t>(p.rows()));
  const auto cols = static_cast<Eigen::Index>(n);
  Eigen::Map<Eigen::MatrixXf>(out.data(), p.rows(), cols) = p * Eigen::Map<const Eigen::MatrixXf>(vectors.data(), p.cols(), cols);
  return out;
}

}  // namespace actformer::codec

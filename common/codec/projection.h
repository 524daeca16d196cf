#pragma once
// The channel-reducing codec's linear part: a k x C matrix P with
// orthonormal rows (shipped in the feature model). An agent sends P f for
// each served vector f (k values instead of C); P^T (P f) is f for any f
// in the row space of P, so the ego decodes the k values with (P E)^T
// (FeatureModel::projected_embedding) without forming P^T (P f).

#include <vector>

#include <Eigen/Core>

namespace actformer::codec {

// n vectors of P.cols() values (vector-major) into n vectors of P.rows().
std::vector<float> project(const Eigen::MatrixXf& p, const std::vector<float>& vectors, std::size_t n);

}  // namespace actformer::codec

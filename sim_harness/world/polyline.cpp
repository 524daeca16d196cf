#include "sim_harness/world/polyline.h"

#include <algorithm>
#include <limits>

namespace actformer::sim {

Polyline::Polyline(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  cumulative_.reserve(points_.size());
  double total = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) total += (points_[i] - points_[i - 1]).norm();
    cumulative_.push_back(total);
  }
}

std::size_t Polyline::segment_at(double s) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t index = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - cumulative_.begin()));
  return std::min(index, points_.size() - 1) - 1;
}

Eigen::Vector2d Polyline::point_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  const double span = cumulative_[i + 1] - cumulative_[i];
  const double t = span > 0 ? (s - cumulative_[i]) / span : 0.0;
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d Polyline::tangent_at(double s) const {
  const std::size_t i = segment_at(std::clamp(s, 0.0, length()));
  const Eigen::Vector2d d = points_[i + 1] - points_[i];
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

double Polyline::project(const Eigen::Vector2d& p) const {
  double best_s = 0, best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d a = points_[i], d = points_[i + 1] - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + t * d - p).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best_s = cumulative_[i] + t * std::sqrt(len2);
    }
  }
  return best_s;
}

}  // namespace actformer::sim

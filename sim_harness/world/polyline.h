#pragma once
// A 2D path parametrized by arc length s in [0, length()].

#include <vector>

#include <Eigen/Core>

namespace actformer::sim {

class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Eigen::Vector2d> points);  // at least two distinct points

  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  Eigen::Vector2d point_at(double s) const;
  // Unit direction of travel at s.
  Eigen::Vector2d tangent_at(double s) const;
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  // Arc length of the point on the path nearest `p`.
  double project(const Eigen::Vector2d& p) const;

 private:
  std::size_t segment_at(double s) const;

  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at each point
};

}  // namespace actformer::sim

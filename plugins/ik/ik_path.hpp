// A path for the effector: a cubic Hermite curve through given points, with Catmull-Rom tangents
// (each point's tangent from its neighbours), over the task's normalised time u in [0, 1].
//
// The points are spread evenly over u: with m points, point k is reached at u = k / (m - 1), so
// the curve passes through every one of them. Interior tangents are (P[k+1] - P[k-1]) / 2 per
// segment; the end tangents are one-sided (P[1] - P[0], P[m-1] - P[m-2]). One point is a fixed
// goal.
#ifndef LIVE_PLUGINS_IK_IK_PATH_HPP
#define LIVE_PLUGINS_IK_IK_PATH_HPP

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace live::ik {

class HermitePath {
 public:
  HermitePath() = default;
  explicit HermitePath(std::vector<glm::dvec3> points) : points_(std::move(points)) {}

  bool empty() const { return points_.empty(); }
  size_t size() const { return points_.size(); }
  const glm::dvec3& point(size_t k) const { return points_[k]; }

  // The u at which the curve passes through point k.
  double u_of_point(size_t k) const {
    return points_.size() < 2 ? 0.0 : static_cast<double>(k) / (points_.size() - 1);
  }

  // The tangent at point k, per unit of segment parameter.
  glm::dvec3 tangent(size_t k) const {
    const size_t last = points_.size() - 1;
    if (last == 0) return glm::dvec3(0.0);
    if (k == 0) return points_[1] - points_[0];
    if (k == last) return points_[last] - points_[last - 1];
    return 0.5 * (points_[k + 1] - points_[k - 1]);
  }

  // The curve at u (clamped to [0, 1]). Allocates nothing.
  glm::dvec3 at(double u) const {
    if (points_.empty()) return glm::dvec3(0.0);
    if (points_.size() == 1 || !(u > 0.0)) return points_.front();
    if (u >= 1.0) return points_.back();
    const double s = u * static_cast<double>(points_.size() - 1);
    const size_t k = std::min(static_cast<size_t>(s), points_.size() - 2);
    const double t = s - static_cast<double>(k);
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t;
    const double h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    return h00 * points_[k] + h10 * tangent(k) + h01 * points_[k + 1] + h11 * tangent(k + 1);
  }

 private:
  std::vector<glm::dvec3> points_;
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_PATH_HPP

#include "ik_surface.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

// The unit direction of `v`, or of `fallback` when v has no length, or +Y.
glm::dvec3 direction_of(const glm::dvec3& v, const glm::dvec3& fallback) {
  if (glm::length(v) > 1e-9) return glm::normalize(v);
  if (glm::length(fallback) > 1e-9) return glm::normalize(fallback);
  return glm::dvec3(0.0, 1.0, 0.0);
}

SurfacePoint box_point(const SurfaceObject& object, const glm::dvec3& viewer,
                       const glm::dvec3& approach, double margin) {
  const glm::dquat to_object = glm::conjugate(object.rotation);
  const glm::dvec3 half = 0.5 * glm::abs(object.size);
  const glm::dvec3 seen = to_object * (viewer - object.position);
  // The face whose plane the viewer is furthest in front of.
  int axis = 0;
  double sign = 1.0, best = -1e300;
  for (int a = 0; a < 3; ++a) {
    for (double s : {1.0, -1.0}) {
      const double in_front = s * seen[a] - half[a];
      if (in_front > best) {
        best = in_front;
        axis = a;
        sign = s;
      }
    }
  }
  glm::dvec3 local = to_object * (approach - object.position);
  local[axis] = sign * half[axis];
  for (int a = 0; a < 3; ++a) {
    if (a == axis) continue;
    const double room = std::max(0.0, half[a] - margin);
    local[a] = std::clamp(local[a], -room, room);
  }
  glm::dvec3 normal(0.0);
  normal[axis] = sign;
  return SurfacePoint{object.position + object.rotation * local, object.rotation * normal};
}

}  // namespace

SurfacePoint surface_point(const SurfaceObject& object, const glm::dvec3& viewer,
                           const glm::dvec3& approach, double margin) {
  switch (object.shape) {
    case LIVE_SHAPE_SPHERE: {
      const double radius = std::fabs(object.size.x);
      const glm::dvec3 n = direction_of(approach - object.position, viewer - object.position);
      return SurfacePoint{object.position + radius * n, n};
    }
    case LIVE_SHAPE_CAPSULE: {
      const double radius = std::fabs(object.size.x);
      const glm::dvec3 axis = object.rotation * glm::dvec3(0.0, 1.0, 0.0);
      const double half = 0.5 * std::fabs(object.size.y);
      const double along = std::clamp(glm::dot(approach - object.position, axis), -half, half);
      const glm::dvec3 centre = object.position + along * axis;
      const glm::dvec3 n = direction_of(approach - centre, viewer - centre);
      return SurfacePoint{centre + radius * n, n};
    }
    default:
      return box_point(object, viewer, approach, margin);
  }
}

}  // namespace live::ik

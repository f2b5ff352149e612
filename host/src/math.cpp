#include "live/host/math.hpp"

#include <cmath>

namespace live {

live_quat slerp(const live_quat& a, const live_quat& b, float t) {
  // glm::slerp takes the shorter arc, and falls back to a linear blend when the inputs are
  // nearly equal, where sin(angle) would lose precision.
  return to_live(glm::slerp(to_glm(a), to_glm(b), t));
}

live_quat normalize(const live_quat& q) {
  const float length_squared = dot(q, q);
  if (!(length_squared > 1e-24f)) return kIdentityQuat;
  const float inverse = 1.0f / std::sqrt(length_squared);
  return live_quat{q.x * inverse, q.y * inverse, q.z * inverse, q.w * inverse};
}

}  // namespace live

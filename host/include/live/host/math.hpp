// The host's math: GLM, and the conversions to and from the SDK's plain C types.
#ifndef LIVE_HOST_MATH_HPP
#define LIVE_HOST_MATH_HPP

#include <live/common.h>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_precision.hpp>

namespace live {

inline glm::quat to_glm(const live_quat& q) {
  return glm::quat(q.w, q.x, q.y, q.z);
}
inline live_quat to_live(const glm::quat& q) {
  return live_quat{q.x, q.y, q.z, q.w};
}
inline glm::vec3 to_glm(const live_vec3& v) {
  return glm::vec3(v.x, v.y, v.z);
}
inline live_vec3 to_live(const glm::vec3& v) {
  return live_vec3{v.x, v.y, v.z};
}

// A column-major bone-to-world matrix's translation: the bone's joint in the world.
inline glm::vec3 translation_of(const live_mat4& m) {
  return glm::vec3(m.m[12], m.m[13], m.m[14]);
}

inline constexpr live_quat kIdentityQuat = {0.0f, 0.0f, 0.0f, 1.0f};

inline float dot(const live_quat& a, const live_quat& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

// Spherical linear interpolation along the shortest arc, from `a` (t = 0) to `b` (t = 1).
live_quat slerp(const live_quat& a, const live_quat& b, float t);

// The unit quaternion in the direction of q; identity when q is (nearly) zero.
live_quat normalize(const live_quat& q);

}  // namespace live

#endif  // LIVE_HOST_MATH_HPP

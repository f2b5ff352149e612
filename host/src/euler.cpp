#include "live/host/euler.hpp"

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

namespace live {

live_quat euler_to_quat(const glm::dvec3& radians, EulerOrder order) {
  const double angles[3] = {radians.x, radians.y, radians.z};
  return sdk::euler_to_quat(angles, order);
}

glm::dvec3 quat_to_euler(const live_quat& q, EulerOrder order) {
  const glm::dmat4 m = glm::mat4_cast(glm::dquat(q.w, q.x, q.y, q.z));
  // GLM extracts the angles in the order's own sequence (t1 about the first axis, ...).
  double t1 = 0, t2 = 0, t3 = 0;
  switch (order) {
    case EulerOrder::XYZ:
      glm::extractEulerAngleXYZ(m, t1, t2, t3);
      return {t1, t2, t3};
    case EulerOrder::XZY:
      glm::extractEulerAngleXZY(m, t1, t2, t3);
      return {t1, t3, t2};
    case EulerOrder::YXZ:
      glm::extractEulerAngleYXZ(m, t1, t2, t3);
      return {t2, t1, t3};
    case EulerOrder::YZX:
      glm::extractEulerAngleYZX(m, t1, t2, t3);
      return {t3, t1, t2};
    case EulerOrder::ZXY:
      glm::extractEulerAngleZXY(m, t1, t2, t3);
      return {t2, t3, t1};
    case EulerOrder::ZYX:
      glm::extractEulerAngleZYX(m, t1, t2, t3);
      return {t3, t2, t1};
  }
  return {0, 0, 0};
}

}  // namespace live

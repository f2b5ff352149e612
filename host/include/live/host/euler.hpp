// Euler angles at the edges: task files, the paper's euler blend mode, BVH.
//
// The conventions are the SDK's (live/cpp/euler.hpp): angles per axis (x, y, z) in radians, and an
// order such as XYZ meaning R = Rx(x) * Ry(y) * Rz(z).
#ifndef LIVE_HOST_EULER_HPP
#define LIVE_HOST_EULER_HPP

#include <live/cpp/euler.hpp>

#include "live/host/math.hpp"

namespace live {

using sdk::EulerOrder;

// The rotation of angles (x, y, z) in radians.
live_quat euler_to_quat(const glm::dvec3& radians, EulerOrder order);

// Angles (x, y, z) in radians whose rotation is q; the middle angle of the order lies in
// [-pi/2, pi/2] and the others in [-pi, pi].
glm::dvec3 quat_to_euler(const live_quat& q, EulerOrder order);

}  // namespace live

#endif  // LIVE_HOST_EULER_HPP

// LIVE SDK, C++ layer: Euler angles at the edges, where people and file formats use them.
//
// Header-only, C++17, no dependency. Angles are always given per axis, (x, y, z), whatever the
// order; the order says how they compose: "XYZ" means R = Rx(x) * Ry(y) * Rz(z), that is a
// rotation about X, then about the new Y, then about the new Z (the convention of GLM's
// eulerAngleXYZ and of BVH channel lists read left to right).
#ifndef LIVE_CPP_EULER_HPP
#define LIVE_CPP_EULER_HPP

#include <cmath>
#include <cstring>

#include "../common.h"

namespace live::sdk {

enum class EulerOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

inline constexpr const char* kEulerOrderNames[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

// Parses "XYZ" (upper case) into `order`; returns false for anything else.
inline bool parse_euler_order(const char* text, EulerOrder& order) {
  for (int i = 0; i < 6; ++i) {
    if (text != nullptr && std::strcmp(text, kEulerOrderNames[i]) == 0) {
      order = static_cast<EulerOrder>(i);
      return true;
    }
  }
  return false;
}

inline const char* euler_order_name(EulerOrder order) {
  return kEulerOrderNames[static_cast<int>(order)];
}

// The axes of an order, outermost first: XYZ gives {0, 1, 2}, ZYX gives {2, 1, 0}.
inline void euler_order_axes(EulerOrder order, int axes[3]) {
  const char* name = euler_order_name(order);
  for (int i = 0; i < 3; ++i)
    axes[i] = name[i] - 'X';
}

// The unit quaternion of Euler angles in radians, computed in double precision.
inline live_quat euler_to_quat(const double radians_xyz[3], EulerOrder order) {
  int axes[3];
  euler_order_axes(order, axes);
  double q[4] = {0, 0, 0, 1};  // x, y, z, w
  for (int i = 0; i < 3; ++i) {
    const double half = 0.5 * radians_xyz[axes[i]];
    double r[4] = {0, 0, 0, std::cos(half)};
    r[axes[i]] = std::sin(half);
    // q = q * r (Hamilton product)
    const double x = q[3] * r[0] + q[0] * r[3] + q[1] * r[2] - q[2] * r[1];
    const double y = q[3] * r[1] - q[0] * r[2] + q[1] * r[3] + q[2] * r[0];
    const double z = q[3] * r[2] + q[0] * r[1] - q[1] * r[0] + q[2] * r[3];
    const double w = q[3] * r[3] - q[0] * r[0] - q[1] * r[1] - q[2] * r[2];
    q[0] = x;
    q[1] = y;
    q[2] = z;
    q[3] = w;
  }
  return live_quat{static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                   static_cast<float>(q[3])};
}

inline constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

}  // namespace live::sdk

#endif  // LIVE_CPP_EULER_HPP

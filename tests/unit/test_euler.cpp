// Euler angles at the edges: every order round-trips, and composes as documented.
#include <gtest/gtest.h>

#include <random>

#include "live/host/euler.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr EulerOrder kOrders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                                  EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};

glm::dquat axis(int index, double radians) {
  glm::dvec3 v(0.0);
  v[index] = 1.0;
  return glm::angleAxis(radians, v);
}

TEST(Euler, EachOrderComposesItsAxesLeftToRight) {
  const glm::dvec3 angles(0.3, -0.7, 1.1);
  for (EulerOrder order : kOrders) {
    int axes[3];
    sdk::euler_order_axes(order, axes);
    const glm::dquat expected = axis(axes[0], angles[axes[0]]) * axis(axes[1], angles[axes[1]]) *
                                axis(axes[2], angles[axes[2]]);
    const live_quat q = euler_to_quat(angles, order);
    const live_quat e{static_cast<float>(expected.x), static_cast<float>(expected.y),
                      static_cast<float>(expected.z), static_cast<float>(expected.w)};
    EXPECT_LT(test::angle_between(q, e), 1e-6) << euler_order_name(order);
  }
}

TEST(Euler, XyzIsGlmEulerAngleXyz) {
  // The documented convention: "XYZ" is R = Rx(x) Ry(y) Rz(z), GLM's eulerAngleXYZ.
  const live_quat q = euler_to_quat({0.2, 0.4, -0.9}, EulerOrder::XYZ);
  const glm::dquat expected = axis(0, 0.2) * axis(1, 0.4) * axis(2, -0.9);
  EXPECT_NEAR(q.x, expected.x, 1e-6);
  EXPECT_NEAR(q.y, expected.y, 1e-6);
  EXPECT_NEAR(q.z, expected.z, 1e-6);
  EXPECT_NEAR(q.w, expected.w, 1e-6);
}

TEST(Euler, EveryOrderRoundTripsWithinItsPrincipalRange) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> outer(-3.0, 3.0);
  std::uniform_real_distribution<double> middle(-1.5, 1.5);
  for (EulerOrder order : kOrders) {
    int axes[3];
    sdk::euler_order_axes(order, axes);
    for (int i = 0; i < 200; ++i) {
      glm::dvec3 angles;
      angles[axes[0]] = outer(random);
      angles[axes[1]] = middle(random);
      angles[axes[2]] = outer(random);
      const glm::dvec3 back = quat_to_euler(euler_to_quat(angles, order), order);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(back[k], angles[k], 2e-5) << euler_order_name(order) << " axis " << k;
      }
    }
  }
}

TEST(Euler, OrderNamesParse) {
  for (EulerOrder order : kOrders) {
    EulerOrder parsed{};
    ASSERT_TRUE(sdk::parse_euler_order(euler_order_name(order), parsed));
    EXPECT_EQ(parsed, order);
  }
  EulerOrder parsed{};
  EXPECT_FALSE(sdk::parse_euler_order("xyz", parsed));
  EXPECT_FALSE(sdk::parse_euler_order("XYX", parsed));
  EXPECT_FALSE(sdk::parse_euler_order(nullptr, parsed));
}

}  // namespace
}  // namespace live

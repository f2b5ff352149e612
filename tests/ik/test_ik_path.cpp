// The effector's path: a cubic Hermite curve with Catmull-Rom tangents through given points.
#include <gtest/gtest.h>

#include "ik_path.hpp"

namespace live::test::ik {
namespace {

using live::ik::HermitePath;

::testing::AssertionResult near(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  if (glm::length(a - b) <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") vs ("
                                       << b.x << ", " << b.y << ", " << b.z << ")";
}

const HermitePath kCorner({glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0)});

TEST(IkPath, TheCurvePassesThroughEveryPointAtItsShareOfTime) {
  const HermitePath path({glm::dvec3(0, 0, 0), glm::dvec3(1, 2, 0), glm::dvec3(-1, 0.5, 3),
                          glm::dvec3(2, 2, 2), glm::dvec3(0, -1, 1)});
  for (size_t k = 0; k < path.size(); ++k) {
    EXPECT_DOUBLE_EQ(path.u_of_point(k), k / 4.0);
    EXPECT_TRUE(near(path.at(path.u_of_point(k)), path.point(k), 1e-12)) << "point " << k;
  }
}

TEST(IkPath, BetweenPointsItIsTheHermiteCubicWithCatmullRomTangents) {
  // Segment 0 at t = 0.5 (u = 0.25): tangents m0 = P1 - P0 = (1, 0, 0) (one-sided at the start)
  // and m1 = (P2 - P0) / 2 = (0.5, 0.5, 0); basis h00 = h01 = 0.5, h10 = 0.125, h11 = -0.125:
  // 0.5 P0 + 0.125 m0 + 0.5 P1 - 0.125 m1 = (0.5625, -0.0625, 0).
  EXPECT_TRUE(near(kCorner.at(0.25), glm::dvec3(0.5625, -0.0625, 0), 1e-15));
  // Segment 1 at t = 0.5 (u = 0.75): m1 = (0.5, 0.5, 0), m2 = P2 - P1 = (0, 1, 0) (one-sided):
  // 0.5 P1 + 0.125 m1 + 0.5 P2 - 0.125 m2 = (1.0625, 0.4375, 0).
  EXPECT_TRUE(near(kCorner.at(0.75), glm::dvec3(1.0625, 0.4375, 0), 1e-15));
  EXPECT_TRUE(near(kCorner.tangent(1), glm::dvec3(0.5, 0.5, 0), 0));
}

TEST(IkPath, TheCurveIsSmoothAcrossPoints) {
  // C1: the velocity just before and just after the middle point agree.
  const double h = 1e-6;
  const glm::dvec3 before = (kCorner.at(0.5) - kCorner.at(0.5 - h)) / h;
  const glm::dvec3 after = (kCorner.at(0.5 + h) - kCorner.at(0.5)) / h;
  EXPECT_TRUE(near(before, after, 1e-4));
  // With 3 points, the segment parameter runs at 2 per unit of u: the velocity in u is twice the
  // Catmull-Rom tangent at the point, (0.5, 0.5, 0).
  EXPECT_TRUE(near(after, 2.0 * glm::dvec3(0.5, 0.5, 0), 1e-4));
}

TEST(IkPath, OutsideZeroToOneTheEndsHoldAndOnePointIsAFixedGoal) {
  EXPECT_TRUE(near(kCorner.at(-0.5), glm::dvec3(0, 0, 0), 0));
  EXPECT_TRUE(near(kCorner.at(1.5), glm::dvec3(1, 1, 0), 0));
  const HermitePath one({glm::dvec3(3, 4, 5)});
  for (double u : {0.0, 0.3, 1.0})
    EXPECT_TRUE(near(one.at(u), glm::dvec3(3, 4, 5), 0));
  const HermitePath two({glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0)});
  // Two points: one-sided tangents equal to the chord, so the curve is the straight line.
  EXPECT_TRUE(near(two.at(0.25), glm::dvec3(0.5, 0, 0), 1e-15));
}

}  // namespace
}  // namespace live::test::ik

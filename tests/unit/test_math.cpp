// The blending layer's slerp (Eberly's polynomial form) against GLM's trigonometric one.
#include <gtest/gtest.h>

#include <random>

#include "live/host/math.hpp"
#include "live_test.hpp"

namespace live {
namespace {

live_quat random_unit(std::mt19937& random) {
  std::normal_distribution<float> normal;
  return normalize(live_quat{normal(random), normal(random), normal(random), normal(random)});
}

TEST(Slerp, MatchesGlmSlerpInDoublePrecision) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> t_of(0.0f, 1.0f);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const live_quat a = random_unit(random);
    const live_quat b = random_unit(random);
    const float t = t_of(random);
    const live_quat fast = slerp(a, b, t);
    // GLM in double precision is the reference; it takes the shorter arc like ours.
    glm::dquat ga(a.w, a.x, a.y, a.z), gb(b.w, b.x, b.y, b.z);
    if (glm::dot(ga, gb) < 0.0) gb = -gb;
    const glm::dquat reference = glm::slerp(ga, gb, static_cast<double>(t));
    const live_quat r{static_cast<float>(reference.x), static_cast<float>(reference.y),
                      static_cast<float>(reference.z), static_cast<float>(reference.w)};
    worst = std::max(worst, test::angle_between(fast, r));
    const float norm = std::sqrt(dot(fast, fast));
    ASSERT_NEAR(norm, 1.0f, 2e-6f);
  }
  EXPECT_LT(worst, 2e-6) << "worst angle from glm::slerp, radians";
}

TEST(Slerp, EndsAreTheInputs) {
  std::mt19937 random(3);
  const live_quat a = random_unit(random);
  const live_quat b = random_unit(random);
  EXPECT_LT(test::angle_between(slerp(a, b, 0.0f), a), 1e-6);
  EXPECT_LT(test::angle_between(slerp(a, b, 1.0f), b), 1e-6);
}

TEST(Slerp, TakesTheShorterArcForOppositeSigns) {
  const live_quat a = test::from_degrees(0, 10, 0);
  live_quat b = test::from_degrees(0, 30, 0);
  b = live_quat{-b.x, -b.y, -b.z, -b.w};  // the same rotation, other hemisphere
  EXPECT_NEAR(test::to_degrees(slerp(a, b, 0.5f)).y, 20.0, 1e-3);
}

TEST(Normalize, ZeroBecomesIdentity) {
  const live_quat q = normalize(live_quat{0, 0, 0, 0});
  EXPECT_EQ(q.w, 1.0f);
  EXPECT_EQ(q.x, 0.0f);
}

}  // namespace
}  // namespace live

// Slerps: the blending layer's batched one against an exact slerp, and the scalar one's contract.
#include <gtest/gtest.h>

#include <random>

#include "live/host/blend.hpp"
#include "live/host/math.hpp"
#include "live_test.hpp"

namespace live {
namespace {

live_quat random_unit(std::mt19937& random) {
  std::normal_distribution<float> normal;
  return normalize(live_quat{normal(random), normal(random), normal(random), normal(random)});
}

// The blending layer slerps the bones two tasks share in one batch, with Eberly's series instead
// of trigonometry; blend.hpp promises it stays within 1e-6 rad of an exact slerp.
TEST(SlerpPairs, MatchesADoublePrecisionSlerpOverTheWholeRange) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> t_of(0.0f, 1.0f);
  constexpr uint32_t kPairs = 20000;
  BlendScratch scratch(kPairs);
  std::vector<live_quat> a(kPairs), b(kPairs), out(kPairs);
  for (uint32_t i = 0; i < kPairs; ++i) {
    a[i] = random_unit(random);
    b[i] = random_unit(random);
    // Every tenth pair nearly equal, where a trigonometric slerp loses precision.
    if (i % 10 == 0) b[i] = normalize(live_quat{a[i].x + 1e-4f, a[i].y, a[i].z, a[i].w});
    scratch.bones[i] = kPairs - 1 - i;  // written back through the bone index
    const float* qa = &a[i].x;
    const float* qb = &b[i].x;
    for (int k = 0; k < 4; ++k) {
      scratch.from[k][i] = qa[k];
      scratch.to[k][i] = qb[k];
    }
    scratch.t[i] = t_of(random);
  }
  slerp_pairs(scratch, kPairs, out);
  double worst = 0.0;
  for (uint32_t i = 0; i < kPairs; ++i) {
    glm::dquat ga(a[i].w, a[i].x, a[i].y, a[i].z), gb(b[i].w, b[i].x, b[i].y, b[i].z);
    if (glm::dot(ga, gb) < 0.0) gb = -gb;  // the shorter arc, as the batch takes
    const glm::dquat r = glm::slerp(ga, gb, static_cast<double>(scratch.t[i]));
    const live_quat reference{static_cast<float>(r.x), static_cast<float>(r.y),
                              static_cast<float>(r.z), static_cast<float>(r.w)};
    const live_quat& got = out[scratch.bones[i]];
    worst = std::max(worst, test::angle_between(got, reference));
    ASSERT_NEAR(std::sqrt(dot(got, got)), 1.0f, 2e-6f) << "pair " << i;
  }
  EXPECT_LT(worst, 1e-6) << "worst angle from the exact slerp, radians";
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

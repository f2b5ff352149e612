// The locomotion MCM walking ACCAD's Male1 (its captured start, walk and stop) to goals at
// several distances and headings relative to where it faces, judged by numbers: where it stops,
// which way it faces, that it ends its own task, how fast any bone turns, how far planted feet
// slide (raw: nothing holds the feet here), and no T-pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "locomotion_test.hpp"

namespace live::test {
namespace {

constexpr float kPi = 3.14159265358979323846f;

struct Target {
  float distance;     // m
  float heading_deg;  // relative to where the character faces
};

class WalkToTarget : public ::testing::TestWithParam<Target> {};

TEST_P(WalkToTarget, StopsOnThePointFacingItAndEndsItself) {
  Standing standing;
  WalkSession probe = stand_session(standing);
  ASSERT_TRUE(probe.session);
  const Target target = GetParam();
  const float direction = standing.yaw + target.heading_deg * kPi / 180.0f;
  const glm::vec2 goal =
      standing.position + target.distance * glm::vec2(std::sin(direction), std::cos(direction));
  const WalkFigures walk = walk_to(goal);
  std::printf(
      "walk %.1f m at %.0f deg: arrived %d at %.2f s, stop error %.3f m, facing error "
      "%.2f deg, %u contacts, raw slide median %.1f cm worst %.1f cm, max angular speed "
      "%.0f deg/s\n",
      target.distance, target.heading_deg, walk.arrived, walk.arrival_time, walk.stop_error,
      std::abs(std::remainder(walk.facing - direction, 2 * kPi)) * 180 / kPi, walk.contacts,
      walk.median_slide * 100, walk.worst_slide * 100, walk.max_angular_speed * 180 / kPi);
  ASSERT_TRUE(walk.arrived) << "the walk did not arrive before its bound";
  EXPECT_LT(walk.stop_error, 0.05f);
  // Facing the goal: the way from where it started, since the goal is a point.
  EXPECT_LT(std::abs(std::remainder(walk.facing - direction, 2 * kPi)), 5.0f * kPi / 180.0f);
  // The task ended itself (well before its bound), after fading out over its fade_out.
  EXPECT_GT(walk.ended_time, 0.0);
  EXPECT_LT(walk.ended_time, kWalkBound - 1.0);
  EXPECT_NEAR(walk.ended_time - walk.arrival_time, kWalkFadeOut, 0.05);
  // What the task reported of itself agrees with the pose.
  EXPECT_NEAR(walk.metric_stop_error, walk.stop_error, 0.01);
  EXPECT_LT(walk.metric_facing_error, 5.0);
  EXPECT_LE(walk.max_angular_speed, 720.0f * kPi / 180.0f);
  EXPECT_EQ(walk.tpose_frames, 0u);
  EXPECT_GE(walk.contacts, 4u);
  // Raw foot slide (no foot planting over it): bounds that catch a regression of the pivot and
  // stride corrections; the plant task holds the feet within 1 cm / 3 cm.
  EXPECT_LT(walk.median_slide, 0.08f);
  EXPECT_LT(walk.worst_slide, 0.35f);
}

TEST(WalkFacing, StopsFacingAGivenHeading) {
  // 4 m straight ahead, to stand facing 60 degrees to the left of the way there: the stop turns
  // the rest pivoting about its planted foot.
  Standing standing;
  WalkSession probe = stand_session(standing);
  ASSERT_TRUE(probe.session);
  const glm::vec2 goal =
      standing.position + 4.0f * glm::vec2(std::sin(standing.yaw), std::cos(standing.yaw));
  const float facing = standing.yaw + 60.0f * kPi / 180.0f;
  const WalkFigures walk = walk_to(goal, nullptr, [&](TaskSpec& spec) {
    spec.params.find("facing")->text = "heading";
    spec.params.find("facing_deg")->number = facing * 180.0 / kPi;
  });
  ASSERT_TRUE(walk.arrived);
  EXPECT_LT(walk.stop_error, 0.05f);
  EXPECT_LT(std::abs(std::remainder(walk.facing - facing, 2 * kPi)), 5.0f * kPi / 180.0f);
  EXPECT_LT(walk.metric_facing_error, 5.0);
  EXPECT_LE(walk.max_angular_speed, 720.0f * kPi / 180.0f);
}

INSTANTIATE_TEST_SUITE_P(DistancesAndHeadings, WalkToTarget,
                         ::testing::Values(Target{2, 0}, Target{2, 90}, Target{2, -90},
                                           Target{2, 180}, Target{3, 45}, Target{3, 135},
                                           Target{4, 0}, Target{4, -135}, Target{6, 0},
                                           Target{6, 90}, Target{6, 180}));

}  // namespace
}  // namespace live::test

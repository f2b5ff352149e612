// The leg planter on its own (plant_leg.hpp), on a leg of the built-in humanoid's proportions
// driven by constructed motions with known answers: a stance foot that the motion under it slides
// along with the hips, a foot that the motion lifts, one it pushes into the ground, one that skims
// the ground fast, and hips that go beyond the leg's reach.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "plant_leg.hpp"

namespace live::ik {
namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr double kDeg = kPi / 180.0;
constexpr double kHeelHeight = 0.08, kToeHeight = 0.02;

// The humanoid's left leg: hip, knee (a hinge about X, 0 to 150 degrees), ankle, toe.
LegSettings humanoid_leg() {
  LegSettings leg;
  leg.joints[0].limit.kind = JointLimit::Kind::swing_twist;
  leg.joints[0].limit.swing_max = 110 * kDeg;
  leg.joints[0].limit.twist_min = -45 * kDeg;
  leg.joints[0].limit.twist_max = 45 * kDeg;
  leg.joints[1].offset = glm::dvec3(0, -0.42, 0);
  leg.joints[1].limit.kind = JointLimit::Kind::euler;
  leg.joints[1].limit.euler_min = glm::dvec3(0, -5 * kDeg, -5 * kDeg);
  leg.joints[1].limit.euler_max = glm::dvec3(150 * kDeg, 5 * kDeg, 5 * kDeg);
  leg.joints[2].offset = glm::dvec3(0, -0.40, 0);
  leg.joints[2].limit.kind = JointLimit::Kind::swing_twist;
  leg.joints[2].limit.swing_max = 45 * kDeg;
  leg.joints[2].limit.twist_min = -20 * kDeg;
  leg.joints[2].limit.twist_max = 20 * kDeg;
  leg.toe_offset = glm::dvec3(0, -0.06, 0.14);
  leg.heel_height = kHeelHeight;
  leg.toe_height = kToeHeight;
  leg.knee_side = glm::dvec3(0, 0, 1);
  return leg;
}

glm::dquat rx(double degrees) {
  return glm::angleAxis(degrees * kDeg, glm::dvec3(1, 0, 0));
}

// A leg pose whose ankle is `ahead` metres in front of the hip and `below` under it, the foot
// level (toe at the heel's height less 6 cm): the thigh swung and the knee bent in the sagittal
// plane, by the law of cosines.
std::array<glm::dquat, 3> leg_reaching(double ahead, double below) {
  const double l1 = 0.42, l2 = 0.40;
  const double d = std::sqrt(ahead * ahead + below * below);
  const double knee = std::acos(std::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0, 1.0));
  const double inner = std::acos(std::clamp((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0));
  const double thigh = std::atan2(ahead, below) + inner;  // forward swing is a turn of -X
  const double bend = 180.0 - knee / kDeg;
  return {rx(-thigh / kDeg), rx(bend), rx(thigh / kDeg - bend)};
}

struct Frame {
  LegFrame leg;
  LegStatus status;
  std::array<glm::dquat, 3> under;
};

// Steps `planter` through `frames` frames; `motion(k, frame)` sets frame k's motion under it.
template <class Motion>
std::vector<Frame> run(LegPlanter& planter, int frames, Motion motion) {
  std::vector<Frame> out;
  for (int k = 0; k < frames; ++k) {
    Frame f;
    motion(k, f.leg);
    f.under = f.leg.rotations;
    f.status = planter.step(k == 0 ? 0.0 : kDt, f.leg);
    out.push_back(f);
  }
  return out;
}

double horizontal_distance(const glm::dvec3& a, const glm::dvec3& b) {
  return std::hypot(a.x - b.x, a.z - b.z);
}

// The ankle and toe of a leg frame, by forward kinematics of its rotations.
void foot_of(const LegSettings& leg, const LegFrame& frame, glm::dvec3& ankle, glm::dvec3& toe) {
  const glm::dquat thigh = frame.base.parent_rotation * frame.rotations[0];
  const glm::dvec3 knee = frame.base.position + thigh * leg.joints[1].offset;
  const glm::dquat shin = thigh * frame.rotations[1];
  ankle = knee + shin * leg.joints[2].offset;
  toe = ankle + shin * frame.rotations[2] * leg.toe_offset;
}

TEST(PlantLeg, HoldsAFootThatTheMotionSlidesWithTheHips) {
  const LegSettings leg = humanoid_leg();
  LegPlanter planter(PlantSettings{}, leg);
  // The hips 4 cm low walk on at 0.5 m/s while the leg under them keeps its pose: its foot,
  // 10 cm ahead at first, would slide 20 cm.
  const auto pose = leg_reaching(0.10, 0.78);
  const auto frames = run(planter, 24, [&](int k, LegFrame& f) {
    f.base.position = glm::dvec3(0, 0.86, 0.5 * k * kDt);
    f.rotations = pose;
  });
  glm::dvec3 first_heel(0.0), first_toe(0.0);
  foot_of(leg, frames[0].leg, first_heel, first_toe);
  ASSERT_NEAR(first_heel.y, kHeelHeight, 1e-9);
  EXPECT_FALSE(frames[0].status.heel_planted) << "no contact without a speed";
  glm::dvec3 under_heel, under_toe;
  LegFrame last_under = frames.back().leg;
  last_under.rotations = frames.back().under;
  foot_of(leg, last_under, under_heel, under_toe);
  EXPECT_GT(horizontal_distance(under_heel, first_heel), 0.18) << "the motion under it slides";
  for (size_t k = 1; k < frames.size(); ++k) {
    EXPECT_TRUE(frames[k].status.heel_planted && frames[k].status.toe_planted) << "frame " << k;
    glm::dvec3 heel, toe;
    foot_of(leg, frames[k].leg, heel, toe);
    EXPECT_LT(horizontal_distance(heel, first_heel), 1e-3) << "frame " << k;
    EXPECT_LT(horizontal_distance(toe, first_toe), 1e-3) << "frame " << k;
    EXPECT_NEAR(heel.y, kHeelHeight, 1e-3) << "frame " << k;
    EXPECT_LT(frames[k].status.lock_error, 1e-3) << "frame " << k;
  }
  EXPECT_EQ(frames[1].status.new_contacts, 2u);
}

TEST(PlantLeg, EasesBackIntoTheMotionWhenTheMotionLiftsTheFoot) {
  const LegSettings leg = humanoid_leg();
  PlantSettings settings;
  LegPlanter planter(settings, leg);
  // Held for 0.2 s while the hips move on; then the motion swings the foot up and forward.
  const int hold = 12, lift = 12, frames_total = 60;
  const auto frames = run(planter, frames_total, [&](int k, LegFrame& f) {
    f.base.position = glm::dvec3(0, 0.86, 0.5 * k * kDt);
    const double u = std::clamp(static_cast<double>(k - hold) / lift, 0.0, 1.0);
    f.rotations = leg_reaching(0.10 + 0.15 * u, 0.78 - 0.12 * u);
  });
  int released = -1;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (released < 0 && frames[k].status.released == ReleaseReason::lifted) released = int(k);
  }
  ASSERT_GT(released, hold) << "the lock let go once the motion lifted the foot";
  // The foot catches up with the motion without a jump: no frame moves it further than the
  // motion under it moves plus the catching up at its fastest (2.5 m/s) and the lift (lift_speed).
  double worst = 0.0;
  for (size_t k = 1; k < frames.size(); ++k) {
    glm::dvec3 a0, t0, a1, t1, u0, ut0, u1, ut1;
    foot_of(leg, frames[k - 1].leg, a0, t0);
    foot_of(leg, frames[k].leg, a1, t1);
    LegFrame under0 = frames[k - 1].leg, under1 = frames[k].leg;
    under0.rotations = frames[k - 1].under;
    under1.rotations = frames[k].under;
    foot_of(leg, under0, u0, ut0);
    foot_of(leg, under1, u1, ut1);
    worst = std::max(worst, glm::length(a1 - a0) - glm::length(u1 - u0));
  }
  EXPECT_LT(worst, (2.5 + settings.lift_speed) * kDt);
  // Once eased out, the output is the motion under it.
  const Frame& last = frames.back();
  EXPECT_FALSE(last.status.solved) << "nothing holds the leg any more";
  for (int j = 0; j < 3; ++j)
    EXPECT_LT(glm::length(last.leg.rotations[j] - last.under[j]), 1e-12);
}

TEST(PlantLeg, KeepsEveryJointAboveItsStandingHeight) {
  const LegSettings leg = humanoid_leg();
  LegPlanter planter(PlantSettings{}, leg);
  // The hips come down 6 cm and go up again with the leg straight: the motion under the planter
  // pushes the foot 6 cm into the ground, toe first (the foot pitched down).
  const auto frames = run(planter, 90, [&](int k, LegFrame& f) {
    const double down = 0.06 * std::sin(kPi * k / 89.0);
    f.base.position = glm::dvec3(0, 0.90 - down, 0.0);
    f.rotations = {glm::dquat(1, 0, 0, 0), glm::dquat(1, 0, 0, 0), rx(10)};
  });
  double deepest_under = 0.0;
  for (const Frame& f : frames) {
    glm::dvec3 heel, toe;
    foot_of(leg, f.leg, heel, toe);
    EXPECT_GE(heel.y, kHeelHeight - 1e-6);
    EXPECT_GE(toe.y, kToeHeight - 1e-6);
    LegFrame under = f.leg;
    under.rotations = f.under;
    foot_of(leg, under, heel, toe);
    deepest_under = std::max(deepest_under, kToeHeight - toe.y);
  }
  EXPECT_GT(deepest_under, 0.06) << "the motion under the planter does go into the ground";
}

TEST(PlantLeg, LiftsAFootThatSkimsTheGroundFast) {
  const LegSettings leg = humanoid_leg();
  PlantSettings settings;
  LegPlanter planter(settings, leg);
  // A swing at 3 m/s with the foot level 5 mm above the ground: no contact (too fast), and the
  // lift keeps both joints `clearance` above standing height once it has come in.
  const auto frames = run(planter, 30, [&](int k, LegFrame& f) {
    f.base.position = glm::dvec3(0, 0.855, 3.0 * k * kDt);
    f.rotations = leg_reaching(0.10, 0.775);
  });
  const int lifted =
      static_cast<int>(std::ceil(settings.clearance / settings.lift_speed / kDt)) + 4;
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_FALSE(frames[k].status.heel_planted || frames[k].status.toe_planted) << "frame " << k;
    if (static_cast<int>(k) < lifted) continue;
    glm::dvec3 heel, toe;
    foot_of(leg, frames[k].leg, heel, toe);
    EXPECT_GE(heel.y - kHeelHeight, settings.clearance - 1e-3) << "frame " << k;
    EXPECT_GE(toe.y - kToeHeight, settings.clearance - 1e-3) << "frame " << k;
  }
}

TEST(PlantLeg, LetsGoOfALockTheLegCannotReachWithoutSnapping) {
  const LegSettings leg = humanoid_leg();
  LegPlanter planter(PlantSettings{}, leg);
  // The hips run on at 1.5 m/s over a foot the motion keeps under them: the lock falls behind
  // until no leg reaches it.
  const auto pose = leg_reaching(0.05, 0.78);
  const auto frames = run(planter, 40, [&](int k, LegFrame& f) {
    f.base.position = glm::dvec3(0, 0.86, 1.5 * k * kDt);
    f.rotations = pose;
  });
  bool let_go = false;
  double largest_turn = 0.0;
  for (size_t k = 1; k < frames.size(); ++k) {
    let_go |= frames[k].status.released == ReleaseReason::unreachable;
    for (int j = 0; j < 3; ++j) {
      const glm::dquat turn =
          glm::conjugate(frames[k - 1].leg.rotations[j]) * frames[k].leg.rotations[j];
      largest_turn = std::max(
          largest_turn,
          2.0 * std::atan2(glm::length(glm::dvec3(turn.x, turn.y, turn.z)), std::fabs(turn.w)));
    }
  }
  EXPECT_TRUE(let_go);
  // No joint turns faster than 720 degrees per second at 60 fps.
  EXPECT_LT(largest_turn / kDeg, 12.0);
}

TEST(PlantLeg, ResetForgetsEveryContact) {
  const LegSettings leg = humanoid_leg();
  LegPlanter planter(PlantSettings{}, leg);
  const auto pose = leg_reaching(0.10, 0.78);
  auto motion = [&](int k, LegFrame& f) {
    f.base.position = glm::dvec3(0, 0.86, 0.5 * k * kDt);
    f.rotations = pose;
  };
  const auto before = run(planter, 5, motion);
  ASSERT_TRUE(before.back().status.heel_planted);
  planter.reset();
  LegFrame f;
  motion(5, f);
  const LegStatus first = planter.step(kDt, f);
  EXPECT_FALSE(first.heel_planted || first.toe_planted);
  EXPECT_FALSE(first.solved);
}

}  // namespace
}  // namespace live::ik

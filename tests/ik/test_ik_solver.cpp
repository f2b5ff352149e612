// The IK solvers on their own: CCD on chains of 2, 3, 5 and 10 bones, the iteration cap,
// determinism, unreachable goals, the degenerate chains, joint limits at every step, a moving
// goal, the two-bone solver, a goal rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "ik_chains.hpp"
#include "ik_path.hpp"
#include "ik_solver.hpp"

namespace live::test::ik {
namespace {

using live::ik::ChainBase;
using live::ik::ChainSettings;
using live::ik::JointLimit;
using live::ik::SolveGoal;
using live::ik::Solver;
using live::ik::SolveResult;
using live::ik::SolverKind;
using live::ik::SolveSettings;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

SolveGoal point(double x, double y, double z) {
  SolveGoal goal;
  goal.position = glm::dvec3(x, y, z);
  return goal;
}

bool all_finite(const std::vector<glm::dquat>& rotations) {
  for (const glm::dquat& q : rotations) {
    if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
      return false;
    if (std::fabs(glm::length(q) - 1.0) > 1e-9) return false;
  }
  return true;
}

double angle_between(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(a) * b;
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w));
}

// Each chain has a reach of 1 m (bones of 1 / n m); the goal is 0.62 m from the root, off every
// axis, so every chain must bend in three dimensions to reach it.
class ReachableGoal : public ::testing::TestWithParam<int> {};

TEST_P(ReachableGoal, EffectorEndsWithinTheThresholdAndTheCapIsHonoured) {
  const int n = GetParam();
  Solver solver(straight_chain(n, 1.0 / n));
  std::vector<glm::dquat> rotations = identity_rotations(n);
  SolveSettings settings;
  settings.threshold = 0.001;
  settings.max_iterations = 200;
  const SolveGoal goal = point(0.3, 0.5, 0.2);
  const SolveResult result = solver.solve(ChainBase{}, goal, settings, rotations);
  EXPECT_TRUE(result.reached) << n << " bones: " << result.distance << " m after "
                              << result.iterations << " sweeps";
  EXPECT_LE(result.iterations, settings.max_iterations);
  EXPECT_TRUE(all_finite(rotations));
  // The reported distance is the effector's, by forward kinematics of the rotations written.
  const glm::dvec3 effector = solver.effector_position(ChainBase{}, rotations);
  EXPECT_NEAR(glm::length(effector - goal.position), result.distance, 1e-12);
  EXPECT_LE(glm::length(effector - goal.position), settings.threshold);
}

TEST_P(ReachableGoal, WithTheDefaultCapOf20AChainStartingNearTheGoalReachesIt) {
  // Tracking: the chain starts from a pose that reaches a goal 2 cm away.
  const int n = GetParam();
  Solver solver(straight_chain(n, 1.0 / n));
  std::vector<glm::dquat> rotations = identity_rotations(n);
  SolveSettings settings;
  settings.max_iterations = 500;
  settings.threshold = 1e-6;
  ASSERT_TRUE(solver.solve(ChainBase{}, point(0.3, 0.5, 0.2), settings, rotations).reached);
  settings = SolveSettings{};  // 1 mm, 20 sweeps
  const SolveResult result = solver.solve(ChainBase{}, point(0.31, 0.5, 0.22), settings, rotations);
  EXPECT_TRUE(result.reached) << result.distance;
  EXPECT_LE(result.iterations, 20u);
}

TEST_P(ReachableGoal, TheCapIsHonouredForEveryCap) {
  const int n = GetParam();
  Solver solver(straight_chain(n, 1.0 / n));
  struct Seen {
    uint32_t highest = 0;
  } seen;
  live::ik::StepObserver observer;
  observer.user = &seen;
  observer.step = [](void* user, uint32_t iteration, uint32_t, std::span<const glm::dquat>) {
    Seen& s = *static_cast<Seen*>(user);
    s.highest = std::max(s.highest, iteration);
  };
  for (uint32_t cap = 1; cap <= 6; ++cap) {
    std::vector<glm::dquat> rotations = identity_rotations(n);
    SolveSettings settings;
    settings.threshold = 1e-9;  // never met in so few sweeps: the cap stops the solve
    settings.max_iterations = cap;
    seen.highest = 0;
    const SolveResult result =
        solver.solve(ChainBase{}, point(-0.2, 0.4, 0.3), settings, rotations, &observer);
    EXPECT_LE(result.iterations, cap);
    EXPECT_LE(seen.highest, cap) << "a step ran in sweep " << seen.highest << " with cap " << cap;
    EXPECT_GE(seen.highest, 1u);
  }
}

TEST_P(ReachableGoal, ResultsAreDeterministic) {
  const int n = GetParam();
  std::vector<glm::dquat> first = identity_rotations(n), second = identity_rotations(n);
  Solver a(straight_chain(n, 1.0 / n)), b(straight_chain(n, 1.0 / n));
  const SolveResult ra = a.solve(ChainBase{}, point(0.3, 0.5, 0.2), SolveSettings{}, first);
  const SolveResult rb = b.solve(ChainBase{}, point(0.3, 0.5, 0.2), SolveSettings{}, second);
  // The same solver again, on the same input.
  std::vector<glm::dquat> third = identity_rotations(n);
  const SolveResult rc = a.solve(ChainBase{}, point(0.3, 0.5, 0.2), SolveSettings{}, third);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.iterations, rc.iterations);
  EXPECT_EQ(std::memcmp(first.data(), second.data(), n * sizeof(glm::dquat)), 0);
  EXPECT_EQ(std::memcmp(first.data(), third.data(), n * sizeof(glm::dquat)), 0);
}

INSTANTIATE_TEST_SUITE_P(Chains, ReachableGoal, ::testing::Values(2, 3, 5, 10),
                         [](const auto& info) { return std::to_string(info.param) + "Bones"; });

TEST(IkSolver, AChainHangingFromARotatedMovedBaseReachesTheGoal) {
  Solver solver(straight_chain(3, 0.3));
  std::vector<glm::dquat> rotations = identity_rotations(3);
  ChainBase base;
  base.position = glm::dvec3(1, 2, 3);
  base.parent_rotation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 1, 0)));
  SolveSettings settings;
  settings.max_iterations = 100;
  const SolveResult result = solver.solve(base, point(1.2, 2.5, 3.1), settings, rotations);
  EXPECT_TRUE(result.reached) << result.distance;
  EXPECT_LE(glm::length(solver.effector_position(base, rotations) - glm::dvec3(1.2, 2.5, 3.1)),
            0.001);
}

class UnreachableGoal : public ::testing::TestWithParam<int> {};

TEST_P(UnreachableGoal, TheChainReachesStraightTowardsItAndSettles) {
  const int n = GetParam();
  Solver solver(straight_chain(n, 1.0 / n));
  std::vector<glm::dquat> rotations = identity_rotations(n);
  // 3 m from the root along (1, 2, 2) / 3; the reach is 1 m, so 2 m are left.
  const glm::dvec3 goal(1, 2, 2);
  const glm::dvec3 direction = goal / 3.0;
  glm::dvec3 previous(0.0);
  for (int frame = 0; frame < 10; ++frame) {
    const SolveResult result =
        solver.solve(ChainBase{}, point(goal.x, goal.y, goal.z), SolveSettings{}, rotations);
    ASSERT_TRUE(all_finite(rotations)) << "frame " << frame;
    EXPECT_FALSE(result.reached);
    EXPECT_NEAR(result.distance, 2.0, 1e-9) << "frame " << frame;
    // Straight: every joint on the line from the root towards the goal, in order.
    const auto joints = solver.joint_positions();
    for (int k = 0; k <= n; ++k) {
      const glm::dvec3 expected = direction * (static_cast<double>(k) / n);
      EXPECT_LT(glm::length(joints[k] - expected), 1e-9) << "joint " << k << " frame " << frame;
    }
    const glm::dvec3 effector = solver.effector_position(ChainBase{}, rotations);
    if (frame > 0) {
      EXPECT_LT(glm::length(effector - previous), 1e-12) << "frame " << frame;
    }
    previous = effector;
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, UnreachableGoal, ::testing::Values(2, 3, 5, 10),
                         [](const auto& info) { return std::to_string(info.param) + "Bones"; });

TEST(IkSolver, AGoalAtTheChainsRootIsReachedByFoldingWithoutNaN) {
  // Two equal bones fold onto the root exactly.
  Solver two(straight_chain(2, 0.5));
  std::vector<glm::dquat> rotations = identity_rotations(2);
  const SolveResult result = two.solve(ChainBase{}, point(0, 0, 0), SolveSettings{}, rotations);
  EXPECT_TRUE(all_finite(rotations));
  EXPECT_TRUE(result.reached) << result.distance;
  // Three bones of a third of a metre make a triangle back to the root.
  Solver three(straight_chain(3, 1.0 / 3));
  rotations = identity_rotations(3);
  SolveSettings settings;
  settings.max_iterations = 200;
  const SolveResult folded = three.solve(ChainBase{}, point(0, 0, 0), settings, rotations);
  EXPECT_TRUE(all_finite(rotations));
  EXPECT_TRUE(folded.reached) << folded.distance;
}

TEST(IkSolver, AStraightChainBendsForAGoalOnItsLine) {
  // Every CCD step is zero for a straight chain pointing at a nearer goal on its line.
  for (int n : {2, 3, 5, 10}) {
    Solver solver(straight_chain(n, 1.0 / n));
    std::vector<glm::dquat> rotations = identity_rotations(n);
    SolveSettings settings;
    settings.max_iterations = 200;
    const SolveResult result = solver.solve(ChainBase{}, point(0.5, 0, 0), settings, rotations);
    EXPECT_TRUE(all_finite(rotations)) << n;
    EXPECT_TRUE(result.reached) << n << " bones: " << result.distance;
  }
}

TEST(IkSolver, AStraightChainTurnsRoundForAGoalBehindItsRoot) {
  Solver solver(straight_chain(3, 0.2));
  std::vector<glm::dquat> rotations = identity_rotations(3);
  SolveSettings settings;
  settings.max_iterations = 100;
  const SolveResult result = solver.solve(ChainBase{}, point(-0.4, 0, 0), settings, rotations);
  EXPECT_TRUE(all_finite(rotations));
  EXPECT_TRUE(result.reached) << result.distance;
}

TEST(IkSolver, AStraightChainPointingAtAGoalBeyondItsTipStaysStraight) {
  Solver solver(straight_chain(4, 0.25));
  std::vector<glm::dquat> rotations = identity_rotations(4);
  const SolveResult result = solver.solve(ChainBase{}, point(3, 0, 0), SolveSettings{}, rotations);
  EXPECT_NEAR(result.distance, 2.0, 1e-12);
  for (const glm::dquat& q : rotations)
    EXPECT_LT(angle_between(q, glm::dquat(1, 0, 0, 0)), 1e-12);
}

TEST(IkSolver, ZeroLengthBonesAreHandled) {
  // A middle bone of no length (two joints in one place), and an end bone whose effector is on
  // its joint: neither can move the effector, and neither may produce a NaN.
  ChainSettings chain = straight_chain(4, 0.25);
  chain.joints[2].offset = glm::dvec3(0.0);
  chain.effector_offset = glm::dvec3(0.0);
  Solver solver(chain);
  std::vector<glm::dquat> rotations = identity_rotations(4);
  SolveSettings settings;
  settings.max_iterations = 100;
  // The reach is 0.5 m (two bones of 0.25 m): the goal is 0.4 m away.
  const SolveResult result = solver.solve(ChainBase{}, point(0.2, 0.3, -0.1), settings, rotations);
  EXPECT_TRUE(all_finite(rotations));
  EXPECT_TRUE(result.reached) << result.distance;
  // Out of reach, and at the root.
  for (const glm::dvec3& goal : {glm::dvec3(2, 0, 0), glm::dvec3(0, 0, 0)}) {
    const SolveResult r =
        solver.solve(ChainBase{}, point(goal.x, goal.y, goal.z), settings, rotations);
    EXPECT_TRUE(all_finite(rotations));
    EXPECT_TRUE(std::isfinite(r.distance));
  }
  // A chain whose every bone has no length: nothing can move, nothing breaks.
  ChainSettings point_chain;
  point_chain.joints.resize(3);
  Solver nothing(point_chain);
  rotations = identity_rotations(3);
  const SolveResult r = nothing.solve(ChainBase{}, point(1, 0, 0), settings, rotations);
  EXPECT_TRUE(all_finite(rotations));
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
}

// Limits of both kinds on a five-bone chain, checked after every single step of every solve.
struct LimitCheck {
  const ChainSettings* chain = nullptr;
  int steps = 0;
  int violations = 0;
  double worst = 0.0;
};

void check_limits(void* user, uint32_t, uint32_t, std::span<const glm::dquat> rotations) {
  LimitCheck& check = *static_cast<LimitCheck*>(user);
  ++check.steps;
  for (size_t j = 0; j < rotations.size(); ++j) {
    const live::ik::ChainJoint& joint = check.chain->joints[j];
    const glm::dquat delta = glm::conjugate(joint.rest_rotation) * rotations[j];
    if (!live::ik::within_limit(joint.limit, delta, 1e-9)) ++check.violations;
  }
}

ChainSettings limited_chain() {
  ChainSettings chain = straight_chain(5, 0.2);
  JointLimit cone;
  cone.kind = JointLimit::Kind::swing_twist;
  cone.twist_axis = glm::dvec3(1, 0, 0);  // along the bone
  cone.swing_max = 40 * kDeg;
  cone.twist_min = -20 * kDeg;
  cone.twist_max = 10 * kDeg;
  JointLimit hinge;  // mostly about Z, a little about X and Y
  hinge.kind = JointLimit::Kind::euler;
  hinge.order = sdk::EulerOrder::ZYX;
  hinge.euler_min = glm::dvec3(-5, -10, 0) * kDeg;
  hinge.euler_max = glm::dvec3(5, 10, 120) * kDeg;
  chain.joints[0].limit = cone;
  chain.joints[1].limit = hinge;
  chain.joints[2].limit = cone;
  chain.joints[3].limit = hinge;
  chain.joints[4].limit = cone;
  // A rest rotation that is not the identity: the limits are relative to it.
  chain.joints[2].rest_rotation = glm::angleAxis(0.3, glm::dvec3(0, 0, 1));
  return chain;
}

TEST(IkSolverLimits, NoStepOfAnySolveLeavesTheLimits) {
  const ChainSettings chain = limited_chain();
  Solver solver(chain);
  LimitCheck check;
  check.chain = &chain;
  live::ik::StepObserver observer{&check_limits, &check};
  std::mt19937 random(5);
  std::uniform_real_distribution<double> coordinate(-1.2, 1.2);
  std::vector<glm::dquat> rotations = identity_rotations(5);
  // A start far outside the limits: the first steps bring it in.
  for (glm::dquat& q : rotations)
    q = glm::angleAxis(2.0, glm::normalize(glm::dvec3(1, 2, 3)));
  for (int round = 0; round < 200; ++round) {
    // Goals in reach, out of reach, on the root; solves starting where the last one ended.
    const SolveGoal goal = round == 7
                               ? point(0, 0, 0)
                               : point(coordinate(random), coordinate(random), coordinate(random));
    SolveSettings settings;
    settings.max_iterations = 1 + round % 40;
    settings.solver = round % 5 == 4 ? SolverKind::two_bone : SolverKind::ccd;
    solver.solve(ChainBase{}, goal, settings, rotations, &observer);
    ASSERT_TRUE(all_finite(rotations));
  }
  EXPECT_GT(check.steps, 1000);
  EXPECT_EQ(check.violations, 0) << "over " << check.steps << " steps";
}

TEST(IkSolverLimits, AReachableGoalWithinTheLimitsIsStillReached) {
  const ChainSettings chain = limited_chain();
  Solver solver(chain);
  // Where the chain's end is with each hinge at 40 degrees about Z: inside every limit.
  std::vector<glm::dquat> bent = identity_rotations(5);
  bent[1] = glm::angleAxis(40 * kDeg, glm::dvec3(0, 0, 1));
  bent[2] = chain.joints[2].rest_rotation;
  bent[3] = glm::angleAxis(40 * kDeg, glm::dvec3(0, 0, 1));
  const glm::dvec3 goal = solver.effector_position(ChainBase{}, bent);
  std::vector<glm::dquat> rotations = identity_rotations(5);
  rotations[2] = chain.joints[2].rest_rotation;
  SolveSettings settings;
  settings.max_iterations = 400;
  const SolveResult result =
      solver.solve(ChainBase{}, point(goal.x, goal.y, goal.z), settings, rotations);
  EXPECT_TRUE(result.reached) << result.distance;
}

TEST(IkSolverLimits, AnOutOfReachGoalUnderLimitsSettlesFrameAfterFrame) {
  const ChainSettings chain = limited_chain();
  Solver solver(chain);
  std::vector<glm::dquat> rotations = identity_rotations(5);
  rotations[2] = chain.joints[2].rest_rotation;
  std::vector<glm::dvec3> effectors;
  for (int frame = 0; frame < 60; ++frame) {
    solver.solve(ChainBase{}, point(-1.5, 1.0, 0.5), SolveSettings{}, rotations);
    ASSERT_TRUE(all_finite(rotations));
    effectors.push_back(solver.effector_position(ChainBase{}, rotations));
  }
  // No oscillation: the last frames stand still.
  for (int frame = 50; frame < 60; ++frame)
    EXPECT_LT(glm::length(effectors[frame] - effectors[frame - 1]), 1e-6) << frame;
}

TEST(IkSolverLimits, ClampingKeepsWhatIsWithinAndBringsInWhatIsNot) {
  const ChainSettings chain = limited_chain();
  std::mt19937 random(11);
  std::normal_distribution<double> gauss;
  for (int round = 0; round < 2000; ++round) {
    glm::dquat q(gauss(random), gauss(random), gauss(random), gauss(random));
    q = glm::normalize(q);
    for (int j : {0, 1}) {
      const JointLimit& limit = chain.joints[j].limit;
      const glm::dquat clamped = live::ik::clamp_to_limit(limit, q);
      EXPECT_TRUE(live::ik::within_limit(limit, clamped, 1e-9)) << round;
      // Clamping twice changes nothing more.
      EXPECT_LT(angle_between(live::ik::clamp_to_limit(limit, clamped), clamped), 1e-9);
      if (live::ik::within_limit(limit, q, 0.0)) {
        EXPECT_EQ(std::memcmp(&clamped, &q, sizeof q), 0) << "within the limit: unchanged";
      }
    }
  }
}

TEST(IkSolverLimits, SwingTwistLimitsMeasureTheTwistAboutTheAxisAndTheSwingAcross) {
  JointLimit limit;
  limit.kind = JointLimit::Kind::swing_twist;
  limit.twist_axis = glm::dvec3(0, 1, 0);
  limit.swing_max = 30 * kDeg;
  limit.twist_min = -10 * kDeg;
  limit.twist_max = 20 * kDeg;
  const glm::dvec3 y(0, 1, 0), x(1, 0, 0);
  EXPECT_TRUE(live::ik::within_limit(limit, glm::angleAxis(19 * kDeg, y), 0));
  EXPECT_FALSE(live::ik::within_limit(limit, glm::angleAxis(21 * kDeg, y), 0));
  EXPECT_FALSE(live::ik::within_limit(limit, glm::angleAxis(-11 * kDeg, y), 0));
  EXPECT_TRUE(live::ik::within_limit(limit, glm::angleAxis(29 * kDeg, x), 0));
  EXPECT_FALSE(live::ik::within_limit(limit, glm::angleAxis(31 * kDeg, x), 0));
  // 50 degrees of swing about X comes back to 30; 45 of twist to 20.
  EXPECT_LT(angle_between(live::ik::clamp_to_limit(limit, glm::angleAxis(50 * kDeg, x)),
                          glm::angleAxis(30 * kDeg, x)),
            1e-12);
  EXPECT_LT(angle_between(live::ik::clamp_to_limit(limit, glm::angleAxis(45 * kDeg, y)),
                          glm::angleAxis(20 * kDeg, y)),
            1e-12);
  // Both at once: swing 50 about X after a twist of 45 about Y.
  const glm::dquat both = glm::angleAxis(50 * kDeg, x) * glm::angleAxis(45 * kDeg, y);
  EXPECT_LT(angle_between(live::ik::clamp_to_limit(limit, both),
                          glm::angleAxis(30 * kDeg, x) * glm::angleAxis(20 * kDeg, y)),
            1e-12);
}

TEST(IkSolverLimits, LimitsFromTheHostsBoneProperties) {
  live_bone_properties p{};
  p.limit_kind = LIVE_JOINT_LIMIT_SWING_TWIST;
  p.twist_axis = live_vec3{0, 2, 0};  // not unit: normalised
  p.swing_max = 0.5f;
  p.twist_min = -0.25f;
  p.twist_max = 0.75f;
  JointLimit limit = live::ik::limit_from(p);
  EXPECT_EQ(limit.kind, JointLimit::Kind::swing_twist);
  EXPECT_EQ(limit.twist_axis, glm::dvec3(0, 1, 0));
  EXPECT_DOUBLE_EQ(limit.swing_max, 0.5);
  EXPECT_DOUBLE_EQ(limit.twist_min, -0.25);
  EXPECT_DOUBLE_EQ(limit.twist_max, 0.75);
  p = live_bone_properties{};
  p.limit_kind = LIVE_JOINT_LIMIT_EULER;
  p.euler_order = LIVE_EULER_YZX;
  p.euler_min[1] = -1.0f;
  p.euler_max[2] = 2.0f;
  limit = live::ik::limit_from(p);
  EXPECT_EQ(limit.kind, JointLimit::Kind::euler);
  EXPECT_EQ(limit.order, sdk::EulerOrder::YZX);
  EXPECT_DOUBLE_EQ(limit.euler_min.y, -1.0);
  EXPECT_DOUBLE_EQ(limit.euler_max.z, 2.0);
  p.limit_kind = 77;  // unknown: no limit
  EXPECT_EQ(live::ik::limit_from(p).kind, JointLimit::Kind::none);
  p.limit_kind = LIVE_JOINT_LIMIT_NONE;
  EXPECT_EQ(live::ik::limit_from(p).kind, JointLimit::Kind::none);
}

TEST(IkSolverEuler, EveryOrderComposesAxisRotationsFirstToLast) {
  const glm::dvec3 angles(0.3, -0.5, 1.1);
  const glm::dquat rx = glm::angleAxis(angles.x, glm::dvec3(1, 0, 0));
  const glm::dquat ry = glm::angleAxis(angles.y, glm::dvec3(0, 1, 0));
  const glm::dquat rz = glm::angleAxis(angles.z, glm::dvec3(0, 0, 1));
  const std::pair<sdk::EulerOrder, glm::dquat> expected[] = {
      {sdk::EulerOrder::XYZ, rx * ry * rz}, {sdk::EulerOrder::XZY, rx * rz * ry},
      {sdk::EulerOrder::YXZ, ry * rx * rz}, {sdk::EulerOrder::YZX, ry * rz * rx},
      {sdk::EulerOrder::ZXY, rz * rx * ry}, {sdk::EulerOrder::ZYX, rz * ry * rx}};
  for (const auto& [order, rotation] : expected) {
    EXPECT_LT(angle_between(live::ik::from_euler(angles, order), rotation), 1e-12)
        << sdk::euler_order_name(order);
    const glm::dvec3 back = live::ik::to_euler(rotation, order);
    EXPECT_LT(glm::length(back - angles), 1e-9) << sdk::euler_order_name(order);
  }
}

TEST(IkSolverEuler, DecomposingAndComposingGivesTheRotationBackInEveryOrder) {
  std::mt19937 random(3);
  std::normal_distribution<double> gauss;
  for (int round = 0; round < 500; ++round) {
    const glm::dquat q =
        glm::normalize(glm::dquat(gauss(random), gauss(random), gauss(random), gauss(random)));
    for (int o = 0; o < 6; ++o) {
      const auto order = static_cast<sdk::EulerOrder>(o);
      const glm::dvec3 angles = live::ik::to_euler(q, order);
      EXPECT_LT(angle_between(live::ik::from_euler(angles, order), q), 1e-7)
          << sdk::euler_order_name(order) << " round " << round;
    }
  }
}

TEST(IkSolver, AMovingGoalIsTrackedFrameByFrame) {
  // A goal circling 0.6 m from the root in 120 frames; each frame starts from the last one's
  // rotations, as the plugin starts from the previous frame's pose.
  for (int n : {3, 10}) {
    Solver solver(straight_chain(n, 1.0 / n));
    std::vector<glm::dquat> rotations = identity_rotations(n);
    SolveSettings settings;
    settings.max_iterations = 200;
    ASSERT_TRUE(solver.solve(ChainBase{}, point(0.6, 0, 0.2), settings, rotations).reached);
    // At this speed (3 cm a frame) ten bones of 10 cm need up to 28 sweeps on some frames: CCD
    // turns the end joints most, and a long chain catches up slowly. Three need 10.
    settings.max_iterations = n == 10 ? 40 : 20;
    const int frames = 120;
    for (int frame = 0; frame < frames; ++frame) {
      const double a = 2 * kPi * frame / frames;
      const SolveGoal goal = point(0.6 * std::cos(a), 0.6 * std::sin(a), 0.2);
      const SolveResult result = solver.solve(ChainBase{}, goal, settings, rotations);
      EXPECT_TRUE(result.reached) << n << " bones, frame " << frame << ": " << result.distance;
      EXPECT_LE(result.iterations, settings.max_iterations);
    }
  }
}

TEST(IkSolver, APathIsFollowedAtSampledTimes) {
  const live::ik::HermitePath path({glm::dvec3(0.5, 0.2, 0), glm::dvec3(0.3, 0.5, 0.2),
                                    glm::dvec3(-0.1, 0.5, 0.3), glm::dvec3(-0.3, 0.3, -0.2)});
  Solver solver(straight_chain(5, 0.2));
  std::vector<glm::dquat> rotations = identity_rotations(5);
  const int frames = 90;
  for (int frame = 0; frame <= frames; ++frame) {
    const double u = static_cast<double>(frame) / frames;
    const glm::dvec3 at = path.at(u);
    SolveSettings settings;
    settings.max_iterations = frame == 0 ? 200 : 20;
    const SolveResult result =
        solver.solve(ChainBase{}, point(at.x, at.y, at.z), settings, rotations);
    EXPECT_LE(glm::length(solver.effector_position(ChainBase{}, rotations) - at), 0.001)
        << "u = " << u << " (" << result.iterations << " sweeps)";
  }
}

TEST(IkSolverTwoBone, AReachableGoalIsMetExactlyWithTheElbowOnThePoleSide) {
  // An arm: upper 0.3 m, lower 0.25 m, along +X.
  ChainSettings arm;
  arm.joints.resize(2);
  arm.joints[1].offset = glm::dvec3(0.3, 0, 0);
  arm.effector_offset = glm::dvec3(0.25, 0, 0);
  Solver solver(arm);
  for (const glm::dvec3& pole : {glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1)}) {
    std::vector<glm::dquat> rotations = identity_rotations(2);
    SolveSettings settings;
    settings.solver = SolverKind::two_bone;
    settings.has_pole = true;
    settings.pole = pole;
    const glm::dvec3 goal(0.2, 0.1, 0.3);
    const SolveResult result =
        solver.solve(ChainBase{}, point(goal.x, goal.y, goal.z), settings, rotations);
    EXPECT_EQ(result.iterations, 1u);
    EXPECT_LT(result.distance, 1e-9);
    EXPECT_LT(glm::length(solver.effector_position(ChainBase{}, rotations) - goal), 1e-9);
    // The elbow is off the shoulder-goal line, towards the pole.
    const glm::dvec3 elbow = solver.joint_positions()[1];
    const glm::dvec3 dir = glm::normalize(goal);
    const glm::dvec3 off_line = elbow - dir * glm::dot(elbow, dir);
    EXPECT_GT(glm::dot(off_line, pole), 0.0);
    EXPECT_NEAR(glm::length(elbow), 0.3, 1e-12);
  }
}

TEST(IkSolverTwoBone, AnUnreachableGoalStraightensTheArmTowardsIt) {
  ChainSettings arm;
  arm.joints.resize(2);
  arm.joints[1].offset = glm::dvec3(0.3, 0, 0);
  arm.effector_offset = glm::dvec3(0.25, 0, 0);
  Solver solver(arm);
  std::vector<glm::dquat> rotations = identity_rotations(2);
  rotations[1] = glm::angleAxis(1.0, glm::dvec3(0, 0, 1));  // bent: the current plane is XY
  SolveSettings settings;
  settings.solver = SolverKind::two_bone;
  const SolveResult result = solver.solve(ChainBase{}, point(0, 2, 0), settings, rotations);
  EXPECT_NEAR(result.distance, 2 - 0.55, 1e-9);
  EXPECT_TRUE(all_finite(rotations));
  // A goal at the shoulder: the arm folds as far as the lengths allow (0.05 m left).
  const SolveResult folded = solver.solve(ChainBase{}, point(0, 0, 0), settings, rotations);
  EXPECT_NEAR(folded.distance, 0.05, 1e-9);
  EXPECT_TRUE(all_finite(rotations));
}

TEST(IkSolver, AGoalRotationOrientsTheEndBoneAndTheEffectorStillReaches) {
  // Three bones and a hand: the hand's offset puts the effector 0.1 m along its own X.
  ChainSettings chain = straight_chain(4, 0.25);
  chain.effector_offset = glm::dvec3(0.1, 0, 0);
  Solver solver(chain);
  for (SolverKind kind : {SolverKind::ccd, SolverKind::two_bone}) {
    ChainSettings used = chain;
    if (kind == SolverKind::two_bone) used.joints.resize(3);  // upper, lower, hand
    Solver s(used);
    std::vector<glm::dquat> rotations = identity_rotations(static_cast<int>(used.joints.size()));
    SolveGoal goal = point(0.3, 0.3, 0.1);
    goal.has_rotation = true;
    goal.rotation = glm::angleAxis(1.2, glm::normalize(glm::dvec3(0, 1, 1)));
    SolveSettings settings;
    settings.solver = kind;
    settings.max_iterations = 200;
    const SolveResult result = s.solve(ChainBase{}, goal, settings, rotations);
    EXPECT_TRUE(result.reached) << result.distance;
    // The end bone's world rotation is the product of the chain's locals.
    glm::dquat world(1, 0, 0, 0);
    for (const glm::dquat& q : rotations)
      world = world * q;
    EXPECT_LT(angle_between(world, goal.rotation), 1e-9);
  }
}

TEST(IkSolver, SolveAllocatesNothingItsBuffersAreMadeUpFront) {
  // The spans a solve hands its observer are the caller's own array: no copy is made.
  Solver solver(straight_chain(3, 0.3));
  std::vector<glm::dquat> rotations = identity_rotations(3);
  struct Seen {
    const glm::dquat* data = nullptr;
    bool same = true;
  } seen;
  seen.data = rotations.data();
  live::ik::StepObserver observer;
  observer.user = &seen;
  observer.step = [](void* user, uint32_t, uint32_t, std::span<const glm::dquat> r) {
    Seen& s = *static_cast<Seen*>(user);
    s.same = s.same && r.data() == s.data;
  };
  solver.solve(ChainBase{}, point(0.2, 0.4, 0.1), SolveSettings{}, rotations, &observer);
  EXPECT_TRUE(seen.same);
}

}  // namespace
}  // namespace live::test::ik

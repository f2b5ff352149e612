// Reaching what is reachable, on real characters: random poses within the joint limits of chains
// of the built-in humanoid, of a glTF figure (RiggedFigure, with the limits of
// tests/data/ik/RiggedFigure.character.json) and of a BVH skeleton deep enough for ten bones
// (MakeHuman's, limits in makehuman_tpose.character.json) give goals, positions and orientations,
// that some in-limit pose reaches by construction; the default solver must reach 99% of them
// within 1 mm (and the orientation within its 0.5 degree threshold), from the rest pose and from
// the previous goal's solution, holding every joint within its limit at every step. Goals out of
// reach end no further away than the best of many random in-limit poses, and settle.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "ik_characters.hpp"
#include "live/host/humanoid.hpp"
#include "live/io/load.hpp"
#include "live_test.hpp"

namespace live::test::ik {
namespace {

using live::ik::SolveGoal;
using live::ik::Solver;
using live::ik::SolveResult;
using live::ik::SolverKind;
using live::ik::SolveSettings;

// Every rotation every step of a solve holds, checked against its joint's limit.
struct LimitWatch {
  const live::ik::ChainSettings* chain = nullptr;
  long steps = 0, violations = 0;
  static void step(void* user, uint32_t, uint32_t, std::span<const glm::dquat> rotations) {
    LimitWatch& watch = *static_cast<LimitWatch*>(user);
    ++watch.steps;
    for (size_t j = 0; j < rotations.size(); ++j) {
      const live::ik::ChainJoint& joint = watch.chain->joints[j];
      const glm::dquat delta = glm::conjugate(joint.rest_rotation) * rotations[j];
      if (!live::ik::within_limit(joint.limit, delta, 1e-9)) ++watch.violations;
    }
  }
};

struct Tally {
  int reached = 0, total = 0;
  double worst = 0;  // m
  long steps = 0, violations = 0;
};

glm::dquat end_world(const CharacterChain& chain, const std::vector<glm::dquat>& locals) {
  glm::dquat world = chain.base.parent_rotation;
  for (const glm::dquat& q : locals)
    world = world * q;
  return world;
}

// `count` goals from random in-limit poses, each solved by `settings` from the rest pose or
// from the previous goal's answer.
Tally reach(const CharacterChain& chain, int count, const SolveSettings& settings, bool rotation,
            bool from_previous, uint32_t seed) {
  Solver solver(chain.settings);
  std::mt19937 random(seed);
  LimitWatch watch;
  watch.chain = &chain.settings;
  const live::ik::StepObserver observer{&LimitWatch::step, &watch};
  Tally tally;
  std::vector<glm::dquat> rotations = chain.rest;
  for (int i = 0; i < count; ++i) {
    const std::vector<glm::dquat> pose = random_in_limit_pose(chain.settings, random);
    SolveGoal goal;
    goal.position = solver.effector_position(chain.base, pose);
    goal.has_rotation = rotation;
    goal.rotation = end_world(chain, pose);
    if (!from_previous) rotations = chain.rest;
    const SolveResult result = solver.solve(chain.base, goal, settings, rotations, &observer);
    // The result says what forward kinematics of the rotations written says.
    EXPECT_NEAR(glm::length(solver.effector_position(chain.base, rotations) - goal.position),
                result.distance, 1e-9);
    ++tally.total;
    tally.reached += result.reached ? 1 : 0;
    tally.worst = std::max(tally.worst, result.distance);
  }
  tally.steps = watch.steps;
  tally.violations = watch.violations;
  return tally;
}

void expect_reaches(const std::string& name, const CharacterChain& chain) {
  for (bool rotation : {false, true}) {
    for (bool previous : {false, true}) {
      SCOPED_TRACE(name + (rotation ? ", with rotations" : ", positions") +
                   (previous ? ", from the previous answer" : ", from rest"));
      const Tally t = reach(chain, 300, SolveSettings{}, rotation, previous, 7);
      std::printf("%-24s %zu bones %-9s %-9s reached %d/%d (worst %.3f m)\n", name.c_str(),
                  chain.settings.joints.size(), rotation ? "rotation" : "position",
                  previous ? "previous" : "rest", t.reached, t.total, t.worst);
      EXPECT_GE(t.reached, 0.99 * t.total) << "worst " << t.worst << " m";
      EXPECT_GT(t.steps, 0);
      EXPECT_EQ(t.violations, 0) << "over " << t.steps << " steps";
    }
  }
}

TEST(IkReach, HumanoidChainsOf2To7BonesReachWhatTheirLimitsAllow) {
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const glm::dvec3 palm(-0.085, 0, 0);
  expect_reaches("humanoid arm", character_chain(*humanoid, {"RightArm", "RightForeArm"}));
  expect_reaches("humanoid arm, hand",
                 character_chain(*humanoid, {"RightArm", "RightForeArm", "RightHand"}, &palm));
  expect_reaches(
      "humanoid spine to elbow",
      character_chain(*humanoid, {"Spine", "Chest", "RightShoulder", "RightArm", "RightForeArm"}));
  // The humanoid's longest line.
  expect_reaches("humanoid hips to palm",
                 character_chain(*humanoid,
                                 {"Hips", "Spine", "Chest", "RightShoulder", "RightArm",
                                  "RightForeArm", "RightHand"},
                                 &palm));
}

std::shared_ptr<Character> load(const std::string& model, const std::string& description) {
  io::LoadCharacterOptions options;
  options.description = data_dir() / "ik" / description;
  auto loaded = io::load_character((data_dir() / model).string(), options);
  if (!loaded) ADD_FAILURE() << loaded.error().message;
  return loaded ? loaded.value() : nullptr;
}

TEST(IkReach, GltfFigureChainsOf2To6BonesReachWhatTheirLimitsAllow) {
  const std::shared_ptr<Character> figure =
      load("gltf/RiggedFigure.glb", "RiggedFigure.character.json");
  ASSERT_NE(figure, nullptr);
  // Its limits came from the description: the elbow's is an Euler range.
  const uint32_t elbow = *figure->skeleton->find_bone("arm_joint_R_2");
  ASSERT_EQ(figure->bone_properties[elbow].limit.kind, JointLimit::Kind::euler);
  const glm::dvec3 hand(0, 0.1, 0);  // along the last joint's bone
  expect_reaches("glTF arm", character_chain(*figure, {"arm_joint_R_1", "arm_joint_R_2"}));
  expect_reaches(
      "glTF arm, hand",
      character_chain(*figure, {"arm_joint_R_1", "arm_joint_R_2", "arm_joint_R_3"}, &hand));
  expect_reaches("glTF torso to hand",
                 character_chain(*figure,
                                 {"torso_joint_2", "torso_joint_3", "arm_joint_R_1",
                                  "arm_joint_R_2", "arm_joint_R_3"},
                                 &hand));
  expect_reaches("glTF root to hand",
                 character_chain(*figure,
                                 {"torso_joint_1", "torso_joint_2", "torso_joint_3",
                                  "arm_joint_R_1", "arm_joint_R_2", "arm_joint_R_3"},
                                 &hand));
}

TEST(IkReach, TenBoneChainOfABvhSkeletonReachesWhatItsLimitsAllow) {
  // Neither the humanoid (7) nor the glTF figures (6) have a line of ten bones; MakeHuman's
  // skeleton runs from the spine to the wrist in ten.
  const std::shared_ptr<Character> makehuman =
      load("bvh/makehuman_tpose.bvh", "makehuman_tpose.character.json");
  ASSERT_NE(makehuman, nullptr);
  expect_reaches("BVH spine to wrist",
                 character_chain(*makehuman, {"spine04", "spine03", "spine02", "spine01",
                                              "clavicle.L", "shoulder01.L", "upperarm01.L",
                                              "upperarm02.L", "lowerarm01.L", "lowerarm02.L"}));
}

// The analytic solver, with the limits choosing the bend side and DLS steps after it, on the
// humanoid's arm: the test, where it reached 11 goals of 20.
TEST(IkReach, TwoBoneReachesTheHumanoidArmsGoalsWithinItsLimits) {
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const CharacterChain arm = character_chain(*humanoid, {"RightArm", "RightForeArm"});
  SolveSettings settings;
  settings.solver = SolverKind::two_bone;
  for (bool previous : {false, true}) {
    const Tally t = reach(arm, 300, settings, false, previous, 11);
    std::printf("two_bone humanoid arm %s: reached %d/%d (worst %.3f m)\n",
                previous ? "previous" : "rest", t.reached, t.total, t.worst);
    EXPECT_GE(t.reached, 0.95 * t.total) << "worst " << t.worst;
    EXPECT_EQ(t.violations, 0);
  }
}

// Out of reach: the solver's answer against the best of 4000 random in-limit poses, for goals
// beyond the arm's length and goals behind the back that its limits keep it from.
TEST(IkReach, AnUnreachableGoalEndsAtLeastAsNearAsTheBestOfManyRandomInLimitPoses) {
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const glm::dvec3 palm(-0.085, 0, 0);
  const CharacterChain arm =
      character_chain(*humanoid, {"RightShoulder", "RightArm", "RightForeArm", "RightHand"}, &palm);
  Solver solver(arm.settings);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int compared = 0;
  double worst_margin = -1e9;  // the solver's distance less the random poses' best
  for (int round = 0; round < 30; ++round) {
    glm::dvec3 direction(unit(random), unit(random), unit(random));
    if (round % 2 == 1) direction = glm::dvec3(0.6 + 0.2 * unit(random), unit(random), -1.0);
    const double far = round % 2 == 0 ? 1.0 + 0.5 * std::fabs(unit(random)) : 0.5;
    SolveGoal goal;
    goal.position = arm.base.position + far * glm::normalize(direction);
    double best_random = 1e9;
    for (int sample = 0; sample < 4000; ++sample) {
      const std::vector<glm::dquat> pose = random_in_limit_pose(arm.settings, random);
      best_random = std::min(best_random,
                             glm::length(solver.effector_position(arm.base, pose) - goal.position));
    }
    std::vector<glm::dquat> rotations = arm.rest;
    const SolveResult result = solver.solve(arm.base, goal, SolveSettings{}, rotations);
    if (result.reached) continue;  // some behind-the-back goals are in reach after all
    ++compared;
    worst_margin = std::max(worst_margin, result.distance - best_random);
    EXPECT_LE(result.distance, best_random + 0.001)
        << "round " << round << ": " << result.distance << " m, random best " << best_random;
    // Frame after frame from there, it never goes further away and comes to rest: a later
    // frame may still find a nearer pose (it starts from a different one), never oscillate.
    double previous = result.distance;
    glm::dvec3 effector = solver.effector_position(arm.base, rotations);
    for (int frame = 0; frame < 8; ++frame) {
      const SolveResult again = solver.solve(arm.base, goal, SolveSettings{}, rotations);
      EXPECT_LE(again.distance, previous + 1e-9) << "round " << round << " frame " << frame;
      const glm::dvec3 now = solver.effector_position(arm.base, rotations);
      if (frame >= 5) {
        EXPECT_LT(glm::length(now - effector), 1e-6) << "round " << round << " frame " << frame;
      }
      previous = again.distance;
      effector = now;
    }
  }
  std::printf(
      "%d goals out of reach: the solver ends at most %.4f m further than the best of "
      "4000 random in-limit poses (negative: nearer)\n",
      compared, worst_margin);
  EXPECT_GE(compared, 15);
}

}  // namespace
}  // namespace live::test::ik

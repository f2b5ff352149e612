// Nothing allocates per frame in the ik MCM: neither the solver's solve() on its own (DLS with its
// restarts, CCD and two-bone, limited joints, orientations, directions and aims), nor the real
// plugin's evaluate() inside Session::step, for tasks following a path, holding a point, aiming
// and putting a palm on a surface, with joint limits when the host serves them, and their
// metrics reported every frame.
//
// This executable replaces the global operator new and exports it (ENABLE_EXPORTS), so the
// plugin loaded at run time allocates through it too and is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "ik_chains.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

#include "counting_allocator.hpp"

namespace live {
namespace {

TEST(IkNoAllocation, SolveAllocatesNothing) {
  // Ten bones, every other one limited (a cone, or an Euler hinge), so that DLS holds
  // parameters at their bounds and restarts; goals in and out of reach, with and without an
  // orientation, a direction and an aim.
  live::ik::ChainSettings chain = test::ik::straight_chain(10, 0.1);
  for (int k = 1; k < 10; k += 2) {
    live::ik::JointLimit& limit = chain.joints[k].limit;
    if (k % 4 == 1) {
      limit.kind = live::ik::JointLimit::Kind::swing_twist;
      limit.twist_axis = glm::dvec3(1, 0, 0);
      limit.swing_max = 0.6;
      limit.twist_min = -0.3;
      limit.twist_max = 0.3;
    } else {
      limit.kind = live::ik::JointLimit::Kind::euler;
      limit.euler_min = glm::dvec3(-0.1, -0.1, 0.0);
      limit.euler_max = glm::dvec3(0.1, 0.1, 2.0);
    }
  }
  chain.joints[0].weight = 0.3;
  live::ik::Solver solver(chain);
  std::vector<glm::dquat> rotations = test::ik::identity_rotations(10);
  live::ik::SolveSettings settings;
  live::ik::SolveGoal goal;
  const live::ik::SolverKind kinds[] = {live::ik::SolverKind::dls, live::ik::SolverKind::ccd,
                                        live::ik::SolverKind::two_bone};
  const long before = g_allocations.load();
  for (int frame = 0; frame < 300; ++frame) {
    const double reach = frame % 7 == 0 ? 1.5 : 0.5;  // now and then out of reach
    goal.position = glm::dvec3(reach * std::cos(frame * 0.05), reach * std::sin(frame * 0.05), 0.2);
    goal.has_rotation = frame % 4 == 1;
    goal.rotation = glm::angleAxis(0.01 * frame, glm::normalize(glm::dvec3(1, 2, 3)));
    goal.has_direction = frame % 4 == 2;
    goal.direction = glm::dvec3(0, 0, -1);
    goal.aim = frame % 4 == 3;
    settings.solver = kinds[frame % 3];
    solver.solve(live::ik::ChainBase{}, goal, settings, rotations);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TaskSpec ik_task(const PluginRegistry& plugins, std::string id, std::vector<std::string> bones,
                 std::vector<std::string> chain) {
  TaskSpec spec;
  spec.id = std::move(id);
  spec.mcm = "ik";
  spec.bones = std::move(bones);
  spec.start = 0;
  spec.end = 10;
  spec.params = ParamSet::defaults(*plugins.find_mcm("ik").descriptor);
  spec.params.find("chain")->texts = std::move(chain);
  return spec;
}

TEST(IkNoAllocation, SteppingASessionWithIkTasksAllocatesNothingAfterTheirStart) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  ASSERT_NE(plugins.find_mcm("ik").descriptor, nullptr);
  Session session(default_scene(), plugins, SessionSettings{});
  // The right wrist follows a path in front of the chest (DLS, the default); the left arm
  // reaches a point with the two-bone solver, its elbow towards the chair; a pose task bends
  // the spine under both.
  TaskSpec path = ik_task(plugins, "path", {"right_arm"}, {"right_arm"});
  path.params.find("path")->numbers = {-0.30, 1.20, 0.40, -0.15, 1.35, 0.42, -0.35, 1.45, 0.35};
  // The host's log allocates (it copies the message): a threshold no frame misses keeps the
  // count to the plugin's own work.
  path.params.find("threshold")->number = 0.05;
  TaskSpec point = ik_task(plugins, "point", {"left_arm"}, {"LeftArm", "LeftForeArm", "LeftHand"});
  point.params.find("goal")->numbers = {0.3, 1.2, 0.4};
  point.params.find("solver")->text = "two_bone";
  point.params.find("goal_rotation")->numbers = {0, 90, 0};
  TaskSpec bend = test::pose_task(plugins, "bend", {"Spine"}, 0, 10, LIVE_PRIORITY_LOW, {10, 0, 0});
  // The head aims at the red box over the chest and neck; the left palm goes onto the box.
  TaskSpec look = ik_task(plugins, "look", {"Chest", "head"}, {"Chest", "Head"});
  look.params.find("goal_object")->text = "red box";
  look.params.find("aim_axis")->numbers = {0, 0, 1};
  look.params.find("joint_weights")->numbers = {0.2, 0.5, 1};
  TaskSpec palm = ik_task(plugins, "palm", {"LeftShoulder", "left_arm"}, {"LeftArm", "LeftHand"});
  palm.params.find("goal_object")->text = "red box";
  palm.params.find("contact")->text = "surface";
  palm.params.find("palm_normal")->numbers = {0, -1, 0};
  palm.params.find("threshold")->number = 0.05;
  palm.params.find("angle_threshold")->number = 90;
  point.params.find("pole_object")->text = "chair";
  for (const TaskSpec* spec : {&path, &point, &bend, &look}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  // Another session for the palm: the left arm is the two-bone task's in the first.
  Session second(default_scene(), plugins, SessionSettings{});
  auto added = second.add_task(palm);
  ASSERT_TRUE(added) << added.error().message;
  second.step();
  session.step();  // frame 0: the tasks start and allocate their state
  const long before = g_allocations.load();
  for (int frame = 1; frame < 240; ++frame) {
    session.step();
    second.step();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace live

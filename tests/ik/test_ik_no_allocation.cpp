// Nothing allocates per frame in the ik MCM: neither the solver's solve() on its own, nor the
// real plugin's evaluate() inside Session::step, for CCD and two-bone tasks following a path and
// holding a point, with joint limits when the host serves them.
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
  live::ik::Solver solver(test::ik::straight_chain(10, 0.1));
  std::vector<glm::dquat> rotations = test::ik::identity_rotations(10);
  live::ik::SolveSettings settings;
  live::ik::SolveGoal goal;
  const long before = g_allocations.load();
  for (int frame = 0; frame < 200; ++frame) {
    goal.position = glm::dvec3(0.5 * std::cos(frame * 0.05), 0.5 * std::sin(frame * 0.05), 0.2);
    goal.has_rotation = frame % 2 == 0;
    settings.solver = frame % 3 == 0 ? live::ik::SolverKind::two_bone : live::ik::SolverKind::ccd;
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
  // The right wrist follows a path in front of the chest (CCD); the left arm reaches a point
  // with the two-bone solver; a pose task bends the spine under both.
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
  for (const TaskSpec* spec : {&path, &point, &bend}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  session.step();  // frame 0: the tasks start and allocate their state
  const long before = g_allocations.load();
  for (int frame = 1; frame < 240; ++frame)
    session.step();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace live

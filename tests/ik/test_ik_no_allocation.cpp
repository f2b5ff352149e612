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

namespace {

std::atomic<long> g_allocations{0};

void* counted(std::size_t size, std::size_t alignment) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  size = size == 0 ? 1 : size;
  if (alignment <= alignof(std::max_align_t)) return std::malloc(size);
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}

void* counted_or_throw(std::size_t size, std::size_t alignment) {
  if (void* p = counted(size, alignment)) return p;
  throw std::bad_alloc();
}

}  // namespace

// Every form of the global allocation functions, so that every allocation is counted and every
// block is freed by the function that matches its allocation (AddressSanitizer checks that).
// GCC cannot see that these replacements are a matched pair and warns about free() in them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
constexpr std::size_t kDefault = alignof(std::max_align_t);
void* operator new(std::size_t n) {
  return counted_or_throw(n, kDefault);
}
void* operator new[](std::size_t n) {
  return counted_or_throw(n, kDefault);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted(n, kDefault);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted(n, kDefault);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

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

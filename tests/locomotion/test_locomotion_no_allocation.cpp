// Nothing allocates per frame in the locomotion plugin: Session::step over a whole walk (its
// start step, the exit into the walking loop, the planning, the stop's entry, the arrival
// correction) allocates nothing between the task's first frames (which build the database and
// report the metrics for the first time) and its arrival (whose one-line status the host keeps).
//
// The global allocation functions are replaced and exported (ENABLE_EXPORTS), so the plugin
// loaded at run time allocates through them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "locomotion_test.hpp"

#include "counting_allocator.hpp"

namespace live::test {
namespace {

bool arrived(const Session& session) {
  const Session::TaskMetrics* metrics = session.task_metrics("walk");
  return metrics != nullptr && std::any_of(metrics->begin(), metrics->end(), [](const auto& m) {
           return m.first == "arrived" && m.second == 1.0;
         });
}

TEST(LocomotionNoAllocation, AWalkAllocatesNothingBetweenItsStartAndItsArrival) {
  Standing standing;
  WalkSession run = stand_session(standing);
  ASSERT_TRUE(run.session);
  Session& session = *run.session;
  const glm::vec2 goal = standing.position + 4.0f * glm::vec2(std::sin(standing.yaw + 1.0f),
                                                              std::cos(standing.yaw + 1.0f));
  ASSERT_TRUE(session.add_task(walk_spec(*run.plugins, goal)));
  while (session.time() < kWalkStart + 0.05)  // START, and the metrics' first report
    session.step();
  long during = 0;
  int frames = 0;
  while (session.time() < kWalkBound) {
    const long before = g_allocations.load();
    session.step();
    // The arrival frame sets the task's one-line status, once: left out.
    if (arrived(session)) break;
    during += g_allocations.load() - before;
    ++frames;
  }
  ASSERT_TRUE(arrived(session)) << "the walk did not arrive";
  EXPECT_GT(frames, 200) << "the walk covered its start, loop and stop";
  EXPECT_EQ(during, 0) << "allocations over " << frames << " frames of walking";
}

}  // namespace
}  // namespace live::test

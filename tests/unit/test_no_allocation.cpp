// Nothing allocates per frame on the hot path: the whole Session::step (states, winners, the
// real pose plugin's evaluate through the C ABI, blending, forward kinematics) over frames that
// change tasks between RUN and STANDBY and end them.
//
// This executable replaces the global operator new and exports it (ENABLE_EXPORTS), so the
// plugin loaded at run time allocates through it too and is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "live/host/motion_report.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

#include "counting_allocator.hpp"

namespace live {
namespace {

TEST(NoAllocation, SteppingAllocatesNothingOnceTheTasksHaveStarted) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  ASSERT_NE(plugins.find_mcm("pose").descriptor, nullptr);
  for (BlendMode mode : {BlendMode::quaternion, BlendMode::euler}) {
    SessionSettings settings;
    settings.fps = 30.0;
    settings.blend_mode = mode;
    Session session(default_scene(), plugins, settings);
    // Every task starts in the first frame, so only frame 0 may allocate (start_task).
    TaskSpec base = test::pose_task(plugins, "base", {"all"}, 0, 20, LIVE_PRIORITY_LOW, {5, 10, 0});
    TaskSpec a =
        test::pose_task(plugins, "a", {"arms"}, 0, 20, LIVE_PRIORITY_MEDIUM, {0, 40, 0}, 2);
    TaskSpec b =
        test::pose_task(plugins, "b", {"arms"}, 0, 20, LIVE_PRIORITY_MEDIUM, {30, 0, 0}, 3);
    b.weight.shape = LIVE_WEIGHT_BELL;
    b.fade_in = 0.5;
    TaskSpec cover =
        test::pose_task(plugins, "cover", {"all"}, 0, 3, LIVE_PRIORITY_HIGH, {0, 0, 20});
    cover.fade_in = 0.0;
    cover.fade_out = 1.0;  // base goes STANDBY -> RUN while this fades out, then cover ends
    TaskSpec keyed =
        test::pose_task(plugins, "keyed", {"Head"}, 0, 8, LIVE_PRIORITY_HIGH, {0, 0, 0});
    keyed.params.find("keys")->numbers = {0, 0, 0, 0, 0.5, 0, 60, 0, 1, 0, -60, 0};
    keyed.kill_at = 4.0;
    for (const TaskSpec* spec : {&base, &a, &b, &cover, &keyed}) {
      auto added = session.add_task(*spec);
      ASSERT_TRUE(added) << added.error().message;
    }
    session.step();  // frame 0: every task starts (and may allocate its state)
    const long before = g_allocations.load();
    int changes = 0;
    for (int frame = 1; frame < 300; ++frame) {
      session.step();
      changes += static_cast<int>(session.scheduler(0).events().size());
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << blend_mode_name(mode);
    EXPECT_GE(changes, 8) << "the frames covered RUN, STANDBY and KILL transitions";
  }
}

// live.host.underlying-pose/2: the blend of the others before a tracking task, its forward
// kinematics and the task's reads of it (get, get_pose) allocate nothing after the task's start.
TEST(NoAllocation, TrackingAnUnderlyingPoseAllocatesNothingOnceTheTaskHasStarted) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  plugins.load_path(test::test_plugin_dir(), true);
  ASSERT_NE(plugins.find_mcm("follow_underlying").descriptor, nullptr);
  Session session(default_scene(), plugins, SessionSettings{});
  TaskSpec base = test::pose_task(plugins, "base", {"all"}, 0, 20, LIVE_PRIORITY_LOW, {5, 10, 0});
  TaskSpec arms =
      test::pose_task(plugins, "arms", {"arms"}, 0, 20, LIVE_PRIORITY_MEDIUM, {0, 40, 0});
  arms.fade_in = 1.0;
  TaskSpec follow = test::follow_task(plugins, "follow", {"right_arm"}, LIVE_PRIORITY_HIGH);
  for (const TaskSpec* spec : {&base, &arms, &follow}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  session.step();  // frame 0: the tasks start, track, and report their first figures
  const long before = g_allocations.load();
  for (int frame = 1; frame < 120; ++frame)
    session.step();
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(session.scheduler(0).tracking_order().size(), 1u);
  EXPECT_EQ(session.scheduler(0).task_state(2), LIVE_TASK_RUN) << "the follower ran throughout";
}

// live.host.task-metric/1: a generator may report a figure every frame; only the first report of
// a name allocates.
TEST(NoAllocation, ReportingATaskMetricAgainAllocatesNothing) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Session session(default_scene(), plugins, SessionSettings{});
  auto added = session.add_task(
      test::pose_task(plugins, "held", {"Head"}, 0, 20, LIVE_PRIORITY_LOW, {0, 10, 0}));
  ASSERT_TRUE(added) << added.error().message;
  const live_host* host = session.host();
  const auto* metric = static_cast<const live_host_task_metric*>(
      host->get_extension(host, LIVE_HOST_TASK_METRIC_ID));
  ASSERT_NE(metric, nullptr);
  ASSERT_EQ(metric->set_task_metric(host, "held", "error_m", 0.5), LIVE_OK);
  const long before = g_allocations.load();
  for (int frame = 0; frame < 100; ++frame)
    ASSERT_EQ(metric->set_task_metric(host, "held", "error_m", 0.001 * frame), LIVE_OK);
  EXPECT_EQ(g_allocations.load() - before, 0);
  const Session::TaskMetrics* metrics = session.task_metrics("held");
  ASSERT_NE(metrics, nullptr);
  ASSERT_EQ(metrics->size(), 1u);
  EXPECT_DOUBLE_EQ((*metrics)[0].second, 0.099);
}

// The motion report keeps every frame of a run: within the frames it reserved, recording one
// allocates nothing.
TEST(NoAllocation, RecordingTheFramesOfTheMotionReportAllocatesNothing) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Scene scene = default_scene();
  scene.characters.push_back(scene.characters[0]);
  scene.characters[1].name = "second";
  Session session(std::move(scene), plugins, SessionSettings{});
  auto added = session.add_task(
      test::pose_task(plugins, "held", {"arms"}, 0, 20, LIVE_PRIORITY_LOW, {0, 10, 0}));
  ASSERT_TRUE(added) << added.error().message;
  MotionRecorder recorder(session, 300);
  session.step();
  const long before = g_allocations.load();
  recorder.record();
  for (int frame = 1; frame < 300; ++frame) {
    session.step();
    recorder.record();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  ASSERT_EQ(recorder.characters().size(), 2u);
  EXPECT_EQ(recorder.characters()[1].frame_count(), 300u);
}

}  // namespace
}  // namespace live
